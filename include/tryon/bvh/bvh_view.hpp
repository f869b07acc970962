// Plain views of the bounding-volume hierarchies and the queries over them.
// Views are structs of raw pointers, passed by value into per-element functions;
// the owning containers (Lbvh, BruteForce) stay on the host.
#pragma once

#include <cfloat>

#include "tryon/geometry.hpp"

namespace tryon {

// Traversal stack size. Build rejects trees deeper than this (see Lbvh::build);
// keys of 30 Morton bits plus an index tie-break keep real trees far below it.
constexpr int kBvhStackSize = 64;

// An internal node as a traversal reads it: both children's boxes and
// codes in one 64-byte record, so that a step down the tree is one load (the
// GPU's queries are bound by their chains of dependent loads). A child code
// >= 0 is an internal node, < 0 the leaf of primitive ~code.
struct alignas(16) LbvhNode {
  Aabb box[2];   // left, right
  int child[2];  // left, right
  int pad[2];
};
TRYON_INLINE bool is_leaf_code(int code) { return code < 0; }
TRYON_INLINE int leaf_code(int prim) { return ~prim; }

// Linear BVH after Karras 2012 (tryon/bvh/lbvh.hpp), as the queries see it:
// the root's box and n-1 internal node records, node 0 the root; a tree of
// one primitive has no internal node.
struct LbvhView {
  const Aabb* boxes = nullptr;           // internal node boxes (or the lone leaf's): boxes[0] is the root's
  const LbvhNode* nodes = nullptr;       // n-1 internal nodes
  const unsigned* leaf_prim = nullptr;   // n primitives in leaf order
  int num_prims = 0;

  // The root's code: internal node 0, or the one leaf.
  TRYON_HD int root() const { return num_prims > 1 ? 0 : leaf_code(static_cast<int>(leaf_prim[0])); }
};

// Every primitive is a candidate: the oracle the tests compare the LBVH with.
struct BruteForceView {
  const Aabb* prim_boxes = nullptr;
  int num_prims = 0;
};

// Calls visit(prim) for every primitive whose box overlaps `query`, until
// visit returns false. Primitives come in tree order.
template <class Visit>
TRYON_HD void query_overlap(const LbvhView& bvh, const Aabb& query, Visit&& visit) {
  if (bvh.num_prims == 0 || !overlaps(bvh.boxes[0], query)) return;
  int stack[kBvhStackSize];
  int top = 0;
  stack[top++] = bvh.root();
  while (top > 0) {
    const int code = stack[--top];
    if (is_leaf_code(code)) {
      if (!visit(~code)) return;
      continue;
    }
    const LbvhNode node = bvh.nodes[code];
    if (overlaps(node.box[1], query)) stack[top++] = node.child[1];
    if (overlaps(node.box[0], query)) stack[top++] = node.child[0];
  }
}

template <class Visit>
TRYON_HD void query_overlap(const BruteForceView& bf, const Aabb& query, Visit&& visit) {
  for (int i = 0; i < bf.num_prims; ++i)
    if (overlaps(bf.prim_boxes[i], query) && !visit(i)) return;
}

template <class View, class Visit>
TRYON_HD void query_point(const View& view, Vec3 p, Visit&& visit) {
  query_overlap(view, Aabb{p, p}, visit);
}

// Nearest primitive to p among those closer than sqrt(max_distance2), with a
// radius that shrinks as better primitives are found. distance2(prim) gives a
// primitive's squared distance. Ties go to the lower primitive index, so the
// answer equals brute force exactly. Returns -1 when nothing is in range.
struct Nearest {
  int prim;
  float distance2;
};

template <class Distance2>
TRYON_HD Nearest query_nearest(const LbvhView& bvh, Vec3 p, float max_distance2, Distance2&& distance2) {
  Nearest best{-1, max_distance2};
  if (bvh.num_prims == 0) return best;
  // Each entry keeps its box distance, so a pop can skip nodes that the
  // shrinking radius has since excluded.
  int stack[kBvhStackSize];
  float stack_d2[kBvhStackSize];
  int top = 0;
  stack[top] = bvh.root();
  stack_d2[top++] = distance_squared(bvh.boxes[0], p);
  while (top > 0) {
    --top;
    const int code = stack[top];
    if (stack_d2[top] > best.distance2) continue;
    if (is_leaf_code(code)) {
      const int prim = ~code;
      const float d2 = distance2(prim);
      if (d2 < best.distance2 || (d2 == best.distance2 && (best.prim < 0 || prim < best.prim)))
        best = {prim, d2};
      continue;
    }
    const LbvhNode node = bvh.nodes[code];
    const float dl = distance_squared(node.box[0], p), dr = distance_squared(node.box[1], p);
    // Push the farther child first so that the nearer one is visited first.
    const bool left_first = dl <= dr;
    const int near_child = left_first ? node.child[0] : node.child[1];
    const int far_child = left_first ? node.child[1] : node.child[0];
    const float near_d = left_first ? dl : dr, far_d = left_first ? dr : dl;
    if (far_d <= best.distance2) {
      stack[top] = far_child;
      stack_d2[top++] = far_d;
    }
    if (near_d <= best.distance2) {
      stack[top] = near_child;
      stack_d2[top++] = near_d;
    }
  }
  return best;
}

template <class Distance2>
TRYON_HD Nearest query_nearest(const BruteForceView& bf, Vec3 p, float max_distance2, Distance2&& distance2) {
  Nearest best{-1, max_distance2};
  for (int i = 0; i < bf.num_prims; ++i) {
    if (distance_squared(bf.prim_boxes[i], p) > best.distance2) continue;
    const float d2 = distance2(i);
    if (d2 < best.distance2 || (d2 == best.distance2 && best.prim < 0)) best = {i, d2};
  }
  return best;
}

// Collects up to `capacity` overlaps into `out` and returns how many there
// were in all: a result larger than capacity means the buffer overflowed, and
// the caller must report it (nothing is dropped silently).
template <class View>
TRYON_HD int collect_overlaps(const View& view, const Aabb& query, int* out, int capacity) {
  int count = 0;
  query_overlap(view, query, [&](int prim) {
    if (count < capacity) out[count] = prim;
    ++count;
    return true;
  });
  return count;
}

}  // namespace tryon
