// Plain views of the bounding-volume hierarchies and the queries over them.
// Views are structs of raw pointers, passed by value into per-element functions;
// the owning containers (Lbvh, BruteForce) stay on the host.
#pragma once

#include <cfloat>
#include <cstring>
#include <type_traits>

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

// The threads that answer one query together (query_nearest). OneLane: one
// thread a query, as on the CPU and in the fused kernels. A backend may pass
// a group of `size` lanes instead (the CUDA backend: threads of one warp),
// all of which make the same call for the same query, in lockstep, and get
// the same answer. Such a group provides, beside rank() and sync():
//   unsigned ballot(bool)          bit r set where lane r's argument is true;
//   int count(unsigned mask)       the set bits of mask;
//   int count_below(unsigned mask) those below this lane's bit;
//   int nth_lane(unsigned mask, int n)  the lane of mask's n-th set bit (from 0);
//   T shuffle(T value, int lane)   lane's value (int, float);
//   unsigned min(unsigned), unsigned long long min(unsigned long long)
//                                  the smallest of the lanes';
// and `all`, the mask of every lane. A group (OneLane too) is told of each
// round of a traversal, which takes one entry on each lane: round(), for
// counting them.
struct OneLane {
  static constexpr int size = 1;
  TRYON_HD int rank() const { return 0; }
  TRYON_HD void sync() const {}
  TRYON_HD void round() const {}
};

// Whether a per-element function also takes a group of lanes, as
// f(i, lanes): it says so with `static constexpr bool uses_lanes = true`,
// and f(i) is f(i, OneLane{}). A backend's for_each_lanes runs such a
// function; the others run f(i).
template <class F, class = void>
struct UsesLanes : std::false_type {};
template <class F>
struct UsesLanes<F, std::void_t<decltype(F::uses_lanes)>> : std::bool_constant<F::uses_lanes> {};
template <class F>
constexpr bool uses_lanes_v = UsesLanes<F>::value;

// A backend's for_each may also run a per-element function in the chunks
// that the function lists, each on one GPU block whose threads share a slot
// of the function's `ChunkSlot` type per element, zeroed, in the block's
// fast memory. Such a function says so with `static constexpr bool
// uses_chunks = true` and provides chunk_size (the most elements a chunk),
// chunks() and chunk(c) (chunk c's elements, an IndexRange; the chunks
// together hold every element once, in any order), chunk_blocks (the
// blocks a launch) and chunked() (whether this launch runs in chunks, a
// host call); it takes f(i, chunk), where chunk has holds(lo, hi) (whether
// elements lo to hi are all the chunk's) and slot(element). f(i) is
// f(i, NoChunk{}), the form without slots (the CPU, the fused kernels).
struct IndexRange {
  int begin, end;  // [begin, end)
};
struct NoChunk {
  static constexpr bool has_slots = false;
};
template <class F, class = void>
struct UsesChunks : std::false_type {};
template <class F>
struct UsesChunks<F, std::void_t<decltype(F::uses_chunks)>> : std::bool_constant<F::uses_chunks> {};
template <class F>
constexpr bool uses_chunks_v = UsesChunks<F>::value;

// Nearest primitive to p among those closer than sqrt(max_distance2), with a
// radius that shrinks as better primitives are found. distance2(prim) gives a
// primitive's squared distance. Ties go to the lower primitive index, so the
// answer equals brute force exactly. Returns -1 when nothing is in range.
struct Nearest {
  int prim;
  float distance2;
};

namespace bvh_detail {
// A non-negative float's bits, which order as the float does.
TRYON_INLINE unsigned distance_bits(float d2) {
  unsigned bits;
  std::memcpy(&bits, &d2, sizeof bits);
  return bits;
}
TRYON_INLINE float from_distance_bits(unsigned bits) {
  float d2;
  std::memcpy(&d2, &bits, sizeof d2);
  return d2;
}
// A nearest-query answer as one integer whose order is the answer's order:
// the distance's bits (non-negative floats order as their bits), then the
// index, with -1 (none) after every index.
TRYON_INLINE unsigned long long nearest_key(Nearest n) {
  return (static_cast<unsigned long long>(distance_bits(n.distance2)) << 32) | static_cast<unsigned>(n.prim);
}
TRYON_INLINE Nearest from_nearest_key(unsigned long long key) {
  return Nearest{static_cast<int>(static_cast<unsigned>(key)), from_distance_bits(static_cast<unsigned>(key >> 32))};
}

// One round of work sharing among a query's lanes: each lane that has no
// entry left takes the bottom entry (the largest subtree it holds) of a lane
// that holds two or more, the k-th such lane's for the k-th idle lane.
// Returns false once no lane holds an entry. A lane's entries are
// [bottom, top) of its stack, each with its box distance in stack_d2 (null:
// none kept); a taken entry lands at 0, where an entry of the tree's top
// level may stand, so the stack never needs more room than a lane's own
// traversal.
template <class Lanes>
TRYON_HD bool share_entries(const Lanes& lanes, int* stack, float* stack_d2, int& bottom, int& top) {
  const bool idle = top == bottom;
  const unsigned idle_lanes = lanes.ballot(idle);
  if (idle_lanes == Lanes::all) return false;
  const unsigned spare_lanes = lanes.ballot(top - bottom >= 2);
  const int moves = lanes.count(idle_lanes) < lanes.count(spare_lanes) ? lanes.count(idle_lanes)
                                                                        : lanes.count(spare_lanes);
  if (moves == 0) return true;
  const int idle_rank = lanes.count_below(idle_lanes);
  const bool takes = idle && idle_rank < moves;
  const int from = takes ? lanes.nth_lane(spare_lanes, idle_rank) : lanes.rank();
  const int code = lanes.shuffle(top > bottom ? stack[bottom] : 0, from);
  const float d2 = stack_d2 ? lanes.shuffle(top > bottom ? stack_d2[bottom] : 0.f, from) : 0.f;
  if (takes) {
    stack[0] = code;
    if (stack_d2) stack_d2[0] = d2;
    bottom = 0;
    top = 1;
  } else if (top - bottom >= 2 && lanes.count_below(spare_lanes) < moves) {
    ++bottom;
  }
  return true;
}
}  // namespace bvh_detail

// Calls visit(prim) for every primitive whose box overlaps `query`, until
// visit returns false. With one lane (the default) primitives come in tree
// order. With a group of lanes (OneLane), the lanes share the traversal as
// query_nearest's do: each primitive is visited once, by one lane, and the
// lanes stop after the round in which any lane's visit returned false.
template <class Visit, class Lanes = OneLane>
TRYON_HD void query_overlap(const LbvhView& bvh, const Aabb& query, Visit&& visit, const Lanes& lanes = Lanes{}) {
  if (bvh.num_prims == 0 || !overlaps(bvh.boxes[0], query)) return;
  int stack[kBvhStackSize];
  int bottom = 0, top = 0;  // this lane's entries: [bottom, top)
  if (lanes.rank() == 0) stack[top++] = bvh.root();
  for (;;) {
    if constexpr (Lanes::size > 1) {
      if (!bvh_detail::share_entries(lanes, stack, static_cast<float*>(nullptr), bottom, top)) return;
    } else {
      if (top == 0) return;
    }
    lanes.round();
    bool stop = false;
    if (top > bottom) {
      const int code = stack[--top];
      if (is_leaf_code(code)) {
        stop = !visit(~code);
      } else {
        const LbvhNode node = bvh.nodes[code];
        if (overlaps(node.box[1], query)) stack[top++] = node.child[1];
        if (overlaps(node.box[0], query)) stack[top++] = node.child[0];
      }
    }
    if constexpr (Lanes::size > 1) {
      if (lanes.ballot(stop) != 0u) return;
    } else {
      if (stop) return;
    }
    if (top == bottom) top = bottom = 0;
  }
}

// Every lane of a group visits every overlap.
template <class Visit, class Lanes = OneLane>
TRYON_HD void query_overlap(const BruteForceView& bf, const Aabb& query, Visit&& visit, const Lanes& = Lanes{}) {
  for (int i = 0; i < bf.num_prims; ++i)
    if (overlaps(bf.prim_boxes[i], query) && !visit(i)) return;
}

template <class View, class Visit, class Lanes = OneLane>
TRYON_HD void query_point(const View& view, Vec3 p, Visit&& visit, const Lanes& lanes = Lanes{}) {
  query_overlap(view, Aabb{p, p}, visit, lanes);
}

// With a group of lanes (OneLane above), the lanes walk the tree together:
// each lane keeps its own stack, takes one entry a round, and an idle lane
// takes an entry of a lane with entries to spare; the radius is the
// nearest that any lane has found so far. The answer is the same as one
// lane's: the nearest in (distance, index) order, which no order of visits
// changes.
template <class Distance2, class Lanes = OneLane>
TRYON_HD Nearest query_nearest(const LbvhView& bvh, Vec3 p, float max_distance2, Distance2&& distance2,
                               const Lanes& lanes = Lanes{}) {
  Nearest best{-1, max_distance2};
  if (bvh.num_prims == 0) return best;
  // Each entry keeps its box distance, so a pop can skip nodes that the
  // shrinking radius has since excluded.
  int stack[kBvhStackSize];
  float stack_d2[kBvhStackSize];
  int bottom = 0, top = 0;  // this lane's entries: [bottom, top)
  if (lanes.rank() == 0) {
    stack[0] = bvh.root();
    stack_d2[0] = distance_squared(bvh.boxes[0], p);
    top = 1;
  }
  for (;;) {
    float radius2 = best.distance2;  // the lanes' nearest so far
    if constexpr (Lanes::size > 1) {
      // The distance alone: one 32-bit reduction a round (the index only
      // breaks ties, in the answer's reduction at the end).
      radius2 = bvh_detail::from_distance_bits(lanes.min(bvh_detail::distance_bits(best.distance2)));
      // Entries beyond the radius would be skipped when popped: drop them
      // now, so that no lane is given one.
      while (top > bottom && stack_d2[bottom] > radius2) ++bottom;
      while (top > bottom && stack_d2[top - 1] > radius2) --top;
      if (!bvh_detail::share_entries(lanes, stack, stack_d2, bottom, top)) break;
    } else {
      if (top == 0) break;
    }
    lanes.round();
    while (top > bottom && stack_d2[top - 1] > radius2) --top;
    if (top > bottom) {
      const int code = stack[--top];
      const bool leaf = is_leaf_code(code);
      LbvhNode node{};
      float d2 = 0.f;
      if (leaf) {
        d2 = distance2(~code);
      } else {
        node = bvh.nodes[code];
      }
      if (leaf) {
        const int prim = ~code;
        if (d2 < best.distance2 || (d2 == best.distance2 && (best.prim < 0 || prim < best.prim)))
          best = {prim, d2};
      } else {
        const float dl = distance_squared(node.box[0], p), dr = distance_squared(node.box[1], p);
        // Push the farther child first so that the nearer one is visited first.
        const bool left_first = dl <= dr;
        const int near_child = left_first ? node.child[0] : node.child[1];
        const int far_child = left_first ? node.child[1] : node.child[0];
        const float near_d = left_first ? dl : dr, far_d = left_first ? dr : dl;
        if (far_d <= radius2) {
          stack[top] = far_child;
          stack_d2[top++] = far_d;
        }
        if (near_d <= radius2) {
          stack[top] = near_child;
          stack_d2[top++] = near_d;
        }
      }
    }
    if (top == bottom) top = bottom = 0;
  }
  if constexpr (Lanes::size > 1) best = bvh_detail::from_nearest_key(lanes.min(bvh_detail::nearest_key(best)));
  return best;
}

// Every lane of a group computes the whole answer.
template <class Distance2, class Lanes = OneLane>
TRYON_HD Nearest query_nearest(const BruteForceView& bf, Vec3 p, float max_distance2, Distance2&& distance2,
                               const Lanes& = Lanes{}) {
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
