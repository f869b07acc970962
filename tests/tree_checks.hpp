// Structural checks of built trees, shared by the CPU and CUDA tests.
#pragma once

#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "bvh_cases.hpp"
#include "tryon/bvh/lbvh.hpp"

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

// Lbvh::BatchBuild of trees of these sizes (layouts in turn) leaves each
// tree as its own build does, bit for bit; twice in a row, and then a refit
// of each gives the same boxes. On `Backend` (CpuBackend or CudaBackend).
template <class Backend>
void check_batch_build(const std::vector<int>& sizes) {
  using Tree = Lbvh<Backend>;
  Backend be;
  const std::size_t count = sizes.size();
  std::vector<std::vector<Aabb>> host(count), moved(count);
  std::vector<typename Backend::template Buffer<Aabb>> boxes(count), moved_boxes(count);
  std::vector<std::unique_ptr<Tree>> own, batched;
  std::vector<Tree*> batch_trees;
  std::vector<const Aabb*> batch_boxes;
  const Layout layouts[] = {Layout::random, Layout::clustered, Layout::duplicates};
  for (std::size_t t = 0; t < count; ++t) {
    host[t] = make_soup(sizes[t], layouts[t % 3], static_cast<unsigned>(17 + t)).boxes();
    moved[t] = host[t];
    for (std::size_t i = 0; i < moved[t].size(); ++i) {
      const float shift = 0.001f * static_cast<float>(i % 7);
      moved[t][i].lo = moved[t][i].lo + Vec3{shift, 0.f, -shift};
      moved[t][i].hi = moved[t][i].hi + Vec3{shift, 0.f, -shift};
    }
    boxes[t].upload(host[t]);
    moved_boxes[t].upload(moved[t]);
    own.emplace_back(new Tree(be));
    own.back()->build(boxes[t].data(), sizes[t]);
    batched.emplace_back(new Tree(be));
    batch_trees.push_back(batched.back().get());
    batch_boxes.push_back(boxes[t].data());
  }
  typename Tree::BatchBuild batch(be, batch_trees, batch_boxes, sizes);
  REQUIRE(batch.size() == static_cast<int>(count));
  for (int round = 0; round < 2; ++round) batch.build();
  auto require_same_boxes = [](const std::vector<Aabb>& a, const std::vector<Aabb>& b, std::size_t n) {
    REQUIRE(a.size() >= n);
    REQUIRE(b.size() >= n);
    for (std::size_t i = 0; i < n; ++i) {
      REQUIRE(a[i].lo == b[i].lo);
      REQUIRE(a[i].hi == b[i].hi);
    }
  };
  auto require_same_nodes = [&](const Tree& a, const Tree& b, int n) {
    const auto na = a.nodes().to_host(), nb = b.nodes().to_host();
    for (int i = 0; i < n - 1; ++i)
      for (int k = 0; k < 2; ++k) {
        REQUIRE(na[i].child[k] == nb[i].child[k]);
        REQUIRE(na[i].box[k].lo == nb[i].box[k].lo);
        REQUIRE(na[i].box[k].hi == nb[i].box[k].hi);
      }
  };
  for (std::size_t t = 0; t < count; ++t) {
    const int n = sizes[t];
    INFO("tree " << t << " of " << n << " primitives");
    Tree& a = *own[t];
    Tree& b = *batched[t];
    REQUIRE(b.size() == n);
    if (n == 0) continue;
    const std::size_t internal = n > 1 ? static_cast<std::size_t>(n - 1) : 0;
    // The first k entries (buffers only grow).
    auto prefix = [](auto v, std::size_t k) {
      REQUIRE(v.size() >= k);
      v.resize(k);
      return v;
    };
    const std::size_t leaves = static_cast<std::size_t>(n);
    REQUIRE(prefix(b.codes().to_host(), leaves) == prefix(a.codes().to_host(), leaves));
    REQUIRE(prefix(b.leaf_prim().to_host(), leaves) == prefix(a.leaf_prim().to_host(), leaves));
    REQUIRE(prefix(b.left().to_host(), internal) == prefix(a.left().to_host(), internal));
    REQUIRE(prefix(b.right().to_host(), internal) == prefix(a.right().to_host(), internal));
    REQUIRE(prefix(b.parent().to_host(), 2 * static_cast<std::size_t>(n) - 1) ==
            prefix(a.parent().to_host(), 2 * static_cast<std::size_t>(n) - 1));
    require_same_boxes(b.boxes().to_host(), a.boxes().to_host(), n > 1 ? internal : 1);
    require_same_nodes(a, b, n);
    const int chunks = a.chunk_count().to_host()[0];
    REQUIRE(b.chunk_count().to_host()[0] == chunks);
    auto sorted_chunks = [&](const Tree& tree) {
      const auto c = tree.chunks().to_host();
      std::vector<std::pair<int, int>> v;
      for (int k = 0; k < chunks; ++k) v.push_back({c[k].begin, c[k].end});
      std::sort(v.begin(), v.end());
      return v;
    };
    REQUIRE(sorted_chunks(b) == sorted_chunks(a));
    const BvhStatus sa = a.status(), sb = b.status();
    REQUIRE(sb.depth == sa.depth);
    REQUIRE(sb.non_finite_boxes == sa.non_finite_boxes);
    // The batch left the refit's counters and chunks as a build does.
    a.refit(moved_boxes[t].data(), n);
    b.refit(moved_boxes[t].data(), n);
    require_same_boxes(b.boxes().to_host(), a.boxes().to_host(), n > 1 ? internal : 1);
    require_same_nodes(a, b, n);
  }
}

}  // namespace bvh_cases
