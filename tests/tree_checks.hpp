// Structural checks of built trees, shared by the CPU and CUDA tests.
#pragma once

#include <catch2/catch.hpp>

#include "bvh_cases.hpp"

namespace bvh_cases {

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
  for (int j = 0; j < n; ++j) {
    const Aabb& b = boxes[n - 1 + j];
    const Aabb& want = prim_boxes[leaf_prim[j]];
    REQUIRE(b.lo == want.lo);
    REQUIRE(b.hi == want.hi);
  }
  REQUIRE(parent[0] == -1);
  std::vector<int> reached(2 * n - 1, 0);
  for (int i = 0; i < n - 1; ++i) {
    for (int c : {left[i], right[i]}) {
      REQUIRE(c > 0);
      REQUIRE(c < 2 * n - 1);
      REQUIRE(parent[c] == i);
      REQUIRE(contains(boxes[i], boxes[c]));
      ++reached[c];
    }
  }
  for (int k = 1; k < 2 * n - 1; ++k) REQUIRE(reached[k] == 1);
}

// The internal nodes' records (what the queries read) agree with the tree:
// each child's code (an internal node, or ~primitive for a leaf) and box.
inline void check_node_records(int n, const std::vector<unsigned>& leaf_prim, const std::vector<int>& left,
                               const std::vector<int>& right, const std::vector<Aabb>& boxes,
                               const std::vector<LbvhNode>& nodes) {
  for (int i = 0; i < n - 1; ++i)
    for (int k = 0; k < 2; ++k) {
      const int c = k == 0 ? left[i] : right[i];
      const int want = c >= n - 1 ? leaf_code(static_cast<int>(leaf_prim[c - (n - 1)])) : c;
      REQUIRE(nodes[i].child[k] == want);
      REQUIRE(nodes[i].box[k].lo == boxes[c].lo);
      REQUIRE(nodes[i].box[k].hi == boxes[c].hi);
    }
}

}  // namespace bvh_cases
