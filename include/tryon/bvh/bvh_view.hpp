// Plain views of the bounding-volume hierarchies and the queries over them.
// Views are structs of raw pointers, passed by value into per-element functions;
// the owning containers (Lbvh, BruteForce) stay on the host.
#pragma once

#include <cfloat>

#include "tryon/geometry.hpp"

namespace tryon {

// Most nodes on a root-to-leaf path that a build accepts (see Lbvh::build);
// keys of 30 Morton bits plus an index tie-break keep real trees far below it.
constexpr int kBvhMaxLevels = 64;
// Entries a traversal's stack holds: each step down two levels leaves at
// most three of a node's four grandchildren behind.
constexpr int kBvhTraversalStack = 3 * (kBvhMaxLevels / 2) + 1;

// A child code >= 0 is an internal node, < 0 the leaf of primitive ~code.
TRYON_INLINE bool is_leaf_code(int code) { return code < 0; }
TRYON_INLINE int leaf_code(int prim) { return ~prim; }

// An internal node as the queries read it: its grandchildren, two levels in
// one 128-byte record (a child that is a leaf stands for itself, so 2 to 4
// entries, in tree order), their boxes and codes. A query's time on the GPU
// is its chain of dependent loads, one a step down the tree; on the Rumba
// body two levels a step halve the steps of a nearest query. The boxes are
// stored by axis, so that the host computes the four distances at once;
// unused entries hold an empty box, which no query reaches.
struct alignas(16) LbvhWideNode {
  float lo[3][4];  // [axis][entry]
  float hi[3][4];
  int child[4];
  int count;
  int pad[3];
  TRYON_HD Aabb box(int k) const { return {{lo[0][k], lo[1][k], lo[2][k]}, {hi[0][k], hi[1][k], hi[2][k]}}; }
  TRYON_HD void set_box(int k, const Aabb& b) {
    lo[0][k] = b.lo.x, lo[1][k] = b.lo.y, lo[2][k] = b.lo.z;
    hi[0][k] = b.hi.x, hi[1][k] = b.hi.y, hi[2][k] = b.hi.z;
  }
  // The squared distances from p to the four boxes (distance_squared's
  // arithmetic).
  TRYON_HD void distances_squared(Vec3 p, float* d2) const {
    const float q[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 4; ++k) d2[k] = 0.f;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 4; ++k) {
        const float below = lo[a][k] - q[a], above = q[a] - hi[a][k];
        const float gap = below > 0.f ? below : (above > 0.f ? above : 0.f);
        d2[k] += gap * gap;
      }
  }
};

// Linear BVH after Karras 2012 (tryon/bvh/lbvh.hpp), as the queries see it:
// the root's box and n-1 internal node records, node 0 the root (the
// records of nodes at odd depths are written but not read); a tree of one
// primitive has no internal node.
struct LbvhView {
  const Aabb* boxes = nullptr;           // node boxes: boxes[0] is the root's
  const LbvhWideNode* wide = nullptr;    // per internal node: its grandchildren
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
  int stack[kBvhTraversalStack];
  int top = 0;
  stack[top++] = bvh.root();
  while (top > 0) {
    const int code = stack[--top];
    if (is_leaf_code(code)) {
      if (!visit(~code)) return;
      continue;
    }
    const LbvhWideNode node = bvh.wide[code];
    // Pushed last to first, so that they come off in tree order.
    for (int k = node.count - 1; k >= 0; --k)
      if (overlaps(node.box(k), query)) stack[top++] = node.child[k];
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
  int stack[kBvhTraversalStack];
  float stack_d2[kBvhTraversalStack];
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
    const LbvhWideNode node = bvh.wide[code];
    // The entries in range, nearest last, so that the nearest is visited
    // first (the order changes the work, not the answer).
    float box_d2[4];
    node.distances_squared(p, box_d2);
    int order[4];
    float order_d2[4];
    int in_range = 0;
    for (int k = 0; k < 4; ++k) {
      const float d2 = box_d2[k];
      if (!(d2 <= best.distance2)) continue;  // unused entries: empty boxes, infinitely far
      int at = in_range++;
      for (; at > 0 && order_d2[at - 1] < d2; --at) {
        order[at] = order[at - 1];
        order_d2[at] = order_d2[at - 1];
      }
      order[at] = node.child[k];
      order_d2[at] = d2;
    }
    for (int k = 0; k < in_range; ++k) {
      stack[top] = order[k];
      stack_d2[top++] = order_d2[k];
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
