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

// The internal nodes' records (LbvhWideNode, what the queries read) agree
// with the tree: in place of each child, its code (an internal node, or
// ~primitive for a leaf) and box if it is a leaf, its two children's if it
// is internal, in tree order.
inline void check_node_records(int n, const std::vector<unsigned>& leaf_prim, const std::vector<int>& left,
                               const std::vector<int>& right, const std::vector<Aabb>& boxes,
                               const std::vector<LbvhWideNode>& wide) {
  const auto code_of = [&](int c) { return c >= n - 1 ? leaf_code(static_cast<int>(leaf_prim[c - (n - 1)])) : c; };
  for (int i = 0; i < n - 1; ++i) {
    std::vector<int> entries;  // tree node indices, in tree order
    for (int c : {left[i], right[i]}) {
      if (c >= n - 1) {
        entries.push_back(c);
      } else {
        entries.push_back(left[c]);
        entries.push_back(right[c]);
      }
    }
    REQUIRE(wide[i].count == static_cast<int>(entries.size()));
    for (int j = 0; j < wide[i].count; ++j) {
      REQUIRE(wide[i].child[j] == code_of(entries[j]));
      REQUIRE(wide[i].box(j).lo == boxes[entries[j]].lo);
      REQUIRE(wide[i].box(j).hi == boxes[entries[j]].hi);
    }
    for (int j = wide[i].count; j < 4; ++j) REQUIRE(is_empty(wide[i].box(j)));
  }
}

}  // namespace bvh_cases
