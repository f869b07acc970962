// Structural checks of built trees, shared by the CPU and CUDA tests.
#pragma once

#include <catch2/catch.hpp>

#include "bvh_cases.hpp"

namespace bvh_cases {

// The box of node c of a tree snapshot: an internal node's stored box, a
// leaf's its primitive's (leaves' boxes are not stored).
inline Aabb node_box(int n, int c, const std::vector<unsigned>& leaf_prim, const std::vector<Aabb>& boxes,
                     const std::vector<Aabb>& prim_boxes) {
  return c >= n - 1 ? prim_boxes[leaf_prim[c - (n - 1)]] : boxes[c];
}

// Structural checks of a tree snapshot: each primitive in exactly one leaf,
// each node's box contains its children's, parents consistent.
inline void check_tree(int n, const std::vector<unsigned>& leaf_prim, const std::vector<int>& left,
                       const std::vector<int>& right, const std::vector<int>& parent, const std::vector<Aabb>& boxes,
                       const std::vector<Aabb>& prim_boxes) {
  std::vector<int> seen(n, 0);
  for (unsigned p : leaf_prim) {
    REQUIRE(p < static_cast<unsigned>(n));
    ++seen[p];
  }
  for (int c : seen) REQUIRE(c == 1);
  REQUIRE(boxes.size() == static_cast<std::size_t>(n > 1 ? n - 1 : 1));
  if (n == 1) {  // the lone leaf is the root
    REQUIRE(boxes[0].lo == prim_boxes[0].lo);
    REQUIRE(boxes[0].hi == prim_boxes[0].hi);
  }
  REQUIRE(parent[0] == -1);
  std::vector<int> reached(2 * n - 1, 0);
  for (int i = 0; i < n - 1; ++i) {
    for (int c : {left[i], right[i]}) {
      REQUIRE(c > 0);
      REQUIRE(c < 2 * n - 1);
      REQUIRE(parent[c] == i);
      REQUIRE(contains(boxes[i], node_box(n, c, leaf_prim, boxes, prim_boxes)));
      ++reached[c];
    }
  }
  for (int k = 1; k < 2 * n - 1; ++k) REQUIRE(reached[k] == 1);
}

// The internal nodes' records (what the queries read) agree with the tree:
// each child's code (an internal node, or ~primitive for a leaf) and box.
inline void check_node_records(int n, const std::vector<unsigned>& leaf_prim, const std::vector<int>& left,
                               const std::vector<int>& right, const std::vector<Aabb>& boxes,
                               const std::vector<Aabb>& prim_boxes, const std::vector<LbvhNode>& nodes) {
  for (int i = 0; i < n - 1; ++i)
    for (int k = 0; k < 2; ++k) {
      const int c = k == 0 ? left[i] : right[i];
      const int want = c >= n - 1 ? leaf_code(static_cast<int>(leaf_prim[c - (n - 1)])) : c;
      const Aabb want_box = node_box(n, c, leaf_prim, boxes, prim_boxes);
      REQUIRE(nodes[i].child[k] == want);
      REQUIRE(nodes[i].box[k].lo == want_box.lo);
      REQUIRE(nodes[i].box[k].hi == want_box.hi);
    }
}

}  // namespace bvh_cases
