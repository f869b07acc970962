// Linear BVH after Karras 2012: Morton keys, radix sort, the parallel radix
// tree from longest common prefixes, and boxes bottom-up through atomic
// counters. Written once for every backend.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tryon/bvh/bvh_view.hpp"
#include "tryon/error.hpp"

namespace tryon {
namespace lbvh_detail {

struct MergeBoxes {
  TRYON_HD Aabb operator()(const Aabb& a, const Aabb& b) const { return merge(a, b); }
};

// Reads a box that another thread wrote, past the non-coherent L1 cache.
TRYON_INLINE Aabb load_coherent(const Aabb* box) {
#if defined(__CUDA_ARCH__)
  const float* f = reinterpret_cast<const float*>(box);
  return {{__ldcg(f + 0), __ldcg(f + 1), __ldcg(f + 2)}, {__ldcg(f + 3), __ldcg(f + 4), __ldcg(f + 5)}};
#else
  return *box;
#endif
}
// Reads a box that a thread of this GPU block wrote before a block-scope
// release that this thread has acquired: a block-scope load, which the
// multiprocessor's own L1 may serve.
TRYON_INLINE Aabb load_block_coherent(const Aabb* box) {
#if defined(__CUDA_ARCH__)
  const float* f = reinterpret_cast<const float*>(box);
  float v[6];
  for (int k = 0; k < 6; ++k) asm volatile("ld.relaxed.cta.global.f32 %0, [%1];" : "=f"(v[k]) : "l"(f + k) : "memory");
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
#else
  return *box;
#endif
}
TRYON_INLINE int load_coherent(const int* v) {
#if defined(__CUDA_ARCH__)
  return __ldcg(v);
#else
  return __atomic_load_n(v, __ATOMIC_ACQUIRE);
#endif
}

// A primitive's key: the Morton code of its box's centre in the scene box,
// in the low 30 bits (kMortonBits), below `high` (a batch of trees: the
// tree's index, so that one sort orders every tree's keys; Lbvh::BatchBuild).
constexpr int kMortonBits = 30;
template <class Key>
struct MortonKeys {
  const Aabb* prim_boxes;
  const Aabb* scene;  // one box, in backend memory
  Key high;
  Key* keys;
  std::uint32_t* values;
  int* chunk_count;  // zeroed here, for BuildTopology's list (no launch of its own)
  TRYON_HD void operator()(int i) const {
    keys[i] = high | static_cast<Key>(morton30(to_unit_cube(*scene, centroid(prim_boxes[i]))));
    values[i] = static_cast<std::uint32_t>(i);
    if (i == 0) *chunk_count = 0;
  }
};

// Length of the common prefix of sorted keys i and j; equal codes extend it by
// the index bits, which makes every key unique (Karras 2012, section 4).
TRYON_INLINE int common_prefix(const std::uint32_t* codes, int n, int i, int j) {
  if (j < 0 || j >= n) return -1;
  const std::uint32_t a = codes[i], b = codes[j];
  if (a == b) return 32 + count_leading_zeros(static_cast<std::uint32_t>(i ^ j));
  return count_leading_zeros(a ^ b);
}

// The refit's chunks (RefitBoxes): the largest subtrees of at most this
// many leaves, one GPU block each.
constexpr int kRefitChunkLeaves = 1024;

// One internal node: find its key range and split (Karras 2012, Figure 4).
struct BuildTopology {
  const std::uint32_t* codes;
  int n;
  const unsigned* leaf_prim;
  int* left;
  int* right;
  int* parent;
  int* sibling;
  int* range_end;     // the end of each node's leaf range other than its own index
  IndexRange* chunks;  // the refit's chunks, appended in no set order
  int* chunk_count;    // zeroed (MortonKeys)
  LbvhNode* nodes;     // their child codes
  unsigned* arrivals;  // RefitBoxes' counters, zeroed here (no launch of their own)
  TRYON_HD void operator()(int i) const {
    arrivals[i] = 0u;
    const int d = common_prefix(codes, n, i, i + 1) - common_prefix(codes, n, i, i - 1) >= 0 ? 1 : -1;
    const int delta_min = common_prefix(codes, n, i, i - d);
    int l_max = 2;
    while (common_prefix(codes, n, i, i + l_max * d) > delta_min) l_max *= 2;
    int l = 0;
    for (int t = l_max / 2; t >= 1; t /= 2)
      if (common_prefix(codes, n, i, i + (l + t) * d) > delta_min) l += t;
    const int j = i + l * d;
    const int delta_node = common_prefix(codes, n, i, j);
    int s = 0;
    for (int div = 2;; div *= 2) {
      const int t = (l + div - 1) / div;
      if (common_prefix(codes, n, i, i + (s + t) * d) > delta_node) s += t;
      if (t <= 1) break;
    }
    const int split = i + s * d + (d < 0 ? -1 : 0);
    const int leaf0 = n - 1;
    const int lo = i < j ? i : j, hi = i < j ? j : i;
    // Every node but the root is some node's child, so these writes fill
    // parent and sibling; the root's are set here.
    if (i == 0) parent[0] = sibling[0] = -1;
    const int l_child = lo == split ? leaf0 + split : split;
    const int r_child = hi == split + 1 ? leaf0 + split + 1 : split + 1;
    left[i] = l_child;
    right[i] = r_child;
    range_end[i] = j;
    // A child of at most kRefitChunkLeaves leaves under a node of more is
    // a chunk; so is a small tree's root. The list's order does not change
    // the refit's result, so an atomic append will do.
    if (hi - lo + 1 > kRefitChunkLeaves) {
      if (split - lo + 1 <= kRefitChunkLeaves) chunks[atomic_add(chunk_count, 1)] = {lo, split + 1};
      if (hi - split <= kRefitChunkLeaves) chunks[atomic_add(chunk_count, 1)] = {split + 1, hi + 1};
    } else if (i == 0) {
      chunks[atomic_add(chunk_count, 1)] = {0, n};
    }
    parent[l_child] = i;
    parent[r_child] = i;
    sibling[l_child] = r_child;
    sibling[r_child] = l_child;
    nodes[i].child[0] = lo == split ? leaf_code(static_cast<int>(leaf_prim[split])) : split;
    nodes[i].child[1] = hi == split + 1 ? leaf_code(static_cast<int>(leaf_prim[split + 1])) : split + 1;
  }
};

// One leaf: walk up from its box. The first child to arrive at a node
// stops; the second merges its box (kept in registers) with its sibling's,
// so each node is written once, after its children. The refit of a frame is
// bound by this walk's chain of dependent steps (one a level), so a step
// reads only what it must: the sibling's box, after one acquire-release add;
// the parent and sibling indices do not change and are read ahead of it.
// Leaves' boxes are not stored: a leaf sibling's is the input's (read-only,
// so the leaves have nothing to publish before their add).
// Each node's counter counts both of its children's arrivals at every refit
// since the build cleared it, so the first arrival of a refit finds it even
// and the second odd (unsigned, so it wraps to even): no clearing a refit.
// The node's record (LbvhNode) gets both children's boxes from the same
// thread. Heights, for the tree's depth, only at a build (`height` null: a
// refit, whose topology and depth are the build's).
// In chunks (uses_chunks: on a GPU, a block per subtree of at most
// kRefitChunkLeaves leaves, listed at the build; a refit, not a build), the
// nodes of the block's subtree count their arrivals in the block's shared
// slots, with a block-scope acquire-release add: the walk's lower levels
// then wait for the block's memory, not the device's. The boxes still go
// through global memory, read at block scope after that add (racecheck,
// which checks shared memory only and not the order that atomics give,
// would flag a handoff of boxes in shared memory). Only the nodes above the
// chunks take the device-scope add (on the Rumba body, 12 of the deepest
// leaf's 31 levels).
struct RefitBoxes {
  const Aabb* prim_boxes;
  const unsigned* leaf_prim;
  const int* left;
  const int* parent;
  const int* sibling;
  const int* range_end;       // BuildTopology::range_end
  const IndexRange* chunk_list;  // BuildTopology::chunks
  const int* chunk_count;
  int chunk_blocks;        // blocks a launch in chunks (host value)
  Aabb* boxes;  // internal nodes; a lone leaf's at [0]
  LbvhNode* nodes;
  int* height;         // per internal node, or null
  unsigned* arrivals;  // n-1 counters, even on entry
  int* status;         // [0]: tree depth (written when height is set), [1]: primitives with non-finite boxes
  int n;
  // A primitive's box as its leaf's: empty where it has NaN or Inf.
  TRYON_HD Aabb leaf_box(unsigned prim) const {
    const Aabb b = prim_boxes[prim];
    return is_finite(b.lo) && is_finite(b.hi) ? b : empty_aabb();
  }
  struct ChunkSlot {
    unsigned arrivals;  // zero at the start of the chunk's launch
  };
  static constexpr bool uses_chunks = true;
  static constexpr int chunk_size = kRefitChunkLeaves;
  // A build's refit (heights) runs the plain walk: its walks all take the
  // device-scope add, for the heights. A lone leaf has no chunk.
  bool chunked() const { return height == nullptr && n > 1; }
  TRYON_HD int chunks() const { return *chunk_count; }
  TRYON_HD IndexRange chunk(int c) const { return chunk_list[c]; }
  TRYON_HD void operator()(int i) const { (*this)(i, NoChunk{}); }
  template <class Chunk>
  TRYON_HD void operator()(int i, const Chunk& block) const {
    const int leaf0 = n - 1;
    int node = leaf0 + i;
    const unsigned prim = leaf_prim[i];
    const Aabb input = prim_boxes[prim];
    if (!is_finite(input.lo) || !is_finite(input.hi)) atomic_add(&status[1], 1);
    Aabb box = leaf_box(prim);
    int h = 0;
    int p = parent[node];
    if (p < 0) {  // a lone leaf is the root
      boxes[0] = box;
      if (height) status[0] = 0;
      return;
    }
    while (p >= 0) {
      const int sib = sibling[node], next = parent[p];
      const bool own_is_left = left[p] == node, sib_is_leaf = sib >= leaf0;
      const unsigned sib_prim = sib_is_leaf ? leaf_prim[sib - leaf0] : 0u;
      bool in_chunk = false;  // the node's leaves all in this block's chunk
      if constexpr (Chunk::has_slots) {
        const int end = range_end[p];
        in_chunk = block.holds(p < end ? p : end, p < end ? end : p);
      }
      Aabb sib_box;
      if constexpr (Chunk::has_slots) {
        if (in_chunk) {
          if ((atomic_add_acq_rel_block(&block.slot(p).arrivals, 1u) & 1u) == 0) return;
          sib_box = sib_is_leaf ? leaf_box(sib_prim) : load_block_coherent(&boxes[sib]);
        }
      }
      if (!in_chunk) {
        if ((atomic_add_acq_rel(&arrivals[p], 1u) & 1u) == 0) return;
        sib_box = sib_is_leaf ? leaf_box(sib_prim) : load_coherent(&boxes[sib]);
      }
      nodes[p].box[own_is_left ? 0 : 1] = box;
      nodes[p].box[own_is_left ? 1 : 0] = sib_box;
      box = merge(box, sib_box);
      boxes[p] = box;
      if (height) {
        const int hs = sib_is_leaf ? 0 : load_coherent(&height[sib]);
        h = 1 + (h > hs ? h : hs);
        height[p] = h;
        if (next < 0) status[0] = h;
      }
      node = p;
      p = next;
    }
  }
};

// The stages of many trees' builds as one launch each (Lbvh::BatchBuild):
// element g of the launch is element g - offsets[t] of tree t's stage,
// where offsets[t] <= g < offsets[t + 1] (offsets: count + 1, ascending; a
// tree with no elements in a stage has two equal offsets).
template <class Stage>
struct EachTree {
  const Stage* stages;  // one a tree
  const int* offsets;
  int count;
  TRYON_HD void operator()(int g) const {
    int lo = 0, hi = count;  // offsets[lo] <= g < offsets[hi]
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (offsets[mid] <= g)
        lo = mid;
      else
        hi = mid;
    }
    stages[lo](g - offsets[lo]);
  }
};

// A batch's scene boxes: each tree's primitive boxes merged in kSceneParts
// strided parts, then the parts. Minimum and maximum of finite values are
// exact in any order, so the box is the one a tree's own build reduces
// (with NaN among the boxes, which a build's status counts, it may differ).
constexpr int kSceneParts = 64;
struct ScenePart {
  const Aabb* prim_boxes;
  int n;
  Aabb* parts;  // kSceneParts
  TRYON_HD void operator()(int c) const {
    Aabb b = empty_aabb();
    for (int i = c; i < n; i += kSceneParts) b = merge(b, prim_boxes[i]);
    parts[c] = b;
  }
};
struct SceneMerge {
  const Aabb* parts;  // kSceneParts
  Aabb* scene;
  TRYON_HD void operator()(int) const {
    Aabb b = empty_aabb();
    for (int c = 0; c < kSceneParts; ++c) b = merge(b, parts[c]);
    *scene = b;
  }
};

// A tree's part of a batch's sort, into the tree's own codes and leaf order.
struct SortedCodes {
  const std::uint64_t* keys;     // this tree's, sorted
  const std::uint32_t* values;
  std::uint32_t* codes;
  unsigned* leaf_prim;
  int* parent;   // a lone leaf is the root: set here (BuildTopology sets a tree's root)
  int* sibling;
  int n;
  TRYON_HD void operator()(int i) const {
    codes[i] = static_cast<std::uint32_t>(keys[i] & ((std::uint64_t{1} << kMortonBits) - 1));
    leaf_prim[i] = values[i];
    if (n == 1) parent[0] = sibling[0] = -1;
  }
};

}  // namespace lbvh_detail

// A refit as a sequence of per-element stages, for any executor
// (tryon/cloth/frame.hpp): the backend's launches, or one GPU block of the
// fused path.
struct LbvhRefit {
  Fill<int> clear_status;    // the status entries that the refit writes
  int status_entries;        // 2 at a build (depth and non-finite count), 1 after (non-finite count)
  lbvh_detail::RefitBoxes boxes;
  TRYON_EXEC_TEMPLATE
  template <class Exec>
  TRYON_HD void run(Exec& ex) const {
    const int n = boxes.n;
    if (n == 0) return;
    ex.for_each(status_entries, clear_status);
    ex.for_each(n, boxes);
  }
};

// Build and refit status, read back from the backend.
struct BvhStatus {
  int depth = 0;               // edges from the root to the deepest leaf
  int non_finite_boxes = 0;    // primitives whose box had NaN or Inf
};

template <class Backend>
class Lbvh {
 public:
  using View = LbvhView;
  using Refit = LbvhRefit;

  explicit Lbvh(Backend& backend) : backend_(&backend) {}

  // Builds over n primitive boxes in backend memory. Enqueues the work only;
  // `check` then synchronizes and throws on NaN/Inf boxes or a too-deep tree.
  void build(const Aabb* prim_boxes, int n, bool check = true) {
    if (n < 0) throw InputError("tryon::Lbvh: negative primitive count");
    n_ = n;
    if (n == 0) return;
    resize(n);
    Backend& be = *backend_;
    be.reduce(prim_boxes, static_cast<std::size_t>(n), empty_aabb(), lbvh_detail::MergeBoxes{}, scene_.data());
    be.for_each(n, lbvh_detail::MortonKeys<std::uint32_t>{prim_boxes, scene_.data(), 0u, codes_.data(),
                                                          leaf_prim_.data(), chunk_count_.data()});
    be.sort_pairs(codes_.data(), leaf_prim_.data(), static_cast<std::size_t>(n), lbvh_detail::kMortonBits);
    if (n > 1) {
      be.for_each(n - 1, topology());
    } else {
      be.fill(parent_.data(), 1, -1);  // a lone leaf is the root
      be.fill(sibling_.data(), 1, -1);
    }
    refit_program(prim_boxes, true).run(be);
    if (check) throw_if_invalid();
  }

  // New boxes on the topology of the last build (the body's per-frame path).
  void refit(const Aabb* prim_boxes, int n, bool check = true) {
    if (n != n_) throw InputError("tryon::Lbvh::refit: primitive count " + std::to_string(n) +
                                  " differs from the built tree's " + std::to_string(n_));
    if (n == 0) return;
    refit_program(prim_boxes).run(*backend_);
    if (check) throw_if_invalid();
  }

  // The refit over `prim_boxes` on the topology of the last build, to run
  // later; valid until the next build with another primitive count. With
  // `heights` (the build's own refit) it also measures the depth.
  Refit refit_program(const Aabb* prim_boxes, bool heights = false) {
    return Refit{Fill<int>{heights ? status_.data() : status_.data() + 1, 0},
                 heights ? 2 : 1,
                 lbvh_detail::RefitBoxes{prim_boxes, leaf_prim_.data(), left_.data(), parent_.data(), sibling_.data(),
                                         range_end_.data(), chunks_.data(), chunk_count_.data(),
                                         refit_chunk_blocks(), boxes_.data(), nodes_.data(),
                                         heights ? height_.data() : nullptr,
                                         arrivals_.data(), status_.data(), n_}};
  }

  // Synchronizes and reads the last build's status.
  BvhStatus status() {
    BvhStatus s;
    if (n_ == 0) return s;
    int v[2];
    status_host(v);
    s.depth = v[0];
    s.non_finite_boxes = v[1];
    return s;
  }

  void throw_if_invalid() {
    const BvhStatus s = status();
    if (s.non_finite_boxes > 0)
      throw InputError("tryon::Lbvh: " + std::to_string(s.non_finite_boxes) +
                       " primitive(s) have NaN or Inf coordinates");
    // A stack entry per level is needed during traversal.
    if (s.depth + 1 > kBvhStackSize)
      throw Error("tryon::Lbvh: tree depth " + std::to_string(s.depth) + " exceeds the traversal stack of " +
                  std::to_string(kBvhStackSize));
  }

  View view() const {
    View v;
    v.boxes = boxes_.data();
    v.nodes = nodes_.data();
    v.leaf_prim = leaf_prim_.data();
    v.num_prims = n_;
    return v;
  }
  int size() const { return n_; }

  // Sorted Morton codes and node arrays, for tests and backend comparisons
  // (`boxes`: the internal nodes', or a lone leaf's).
  const typename Backend::template Buffer<std::uint32_t>& codes() const { return codes_; }
  const typename Backend::template Buffer<int>& left() const { return left_; }
  const typename Backend::template Buffer<int>& right() const { return right_; }
  const typename Backend::template Buffer<int>& parent() const { return parent_; }
  const typename Backend::template Buffer<unsigned>& leaf_prim() const { return leaf_prim_; }
  const typename Backend::template Buffer<Aabb>& boxes() const { return boxes_; }
  const typename Backend::template Buffer<LbvhNode>& nodes() const { return nodes_; }
  // The refit's chunks: the first chunk_count()[0] entries of chunks(),
  // in no set order (none for a lone leaf).
  const typename Backend::template Buffer<IndexRange>& chunks() const { return chunks_; }
  const typename Backend::template Buffer<int>& chunk_count() const { return chunk_count_; }

  class BatchBuild;

 private:
  lbvh_detail::BuildTopology topology() {
    return lbvh_detail::BuildTopology{codes_.data(),     n_,
                                      leaf_prim_.data(), left_.data(),
                                      right_.data(),     parent_.data(),
                                      sibling_.data(),   range_end_.data(),
                                      chunks_.data(),    chunk_count_.data(),
                                      nodes_.data(),     arrivals_.data()};
  }
  void resize(int n) {
    const std::size_t nodes = 2 * static_cast<std::size_t>(n) - 1;
    scene_.resize(1);
    codes_.resize(n);
    leaf_prim_.resize(n);
    left_.resize(n > 1 ? n - 1 : 1);
    right_.resize(n > 1 ? n - 1 : 1);
    range_end_.resize(n > 1 ? n - 1 : 1);
    chunks_.resize(n);  // a caterpillar of a tree has nearly a chunk a leaf
    chunk_count_.resize(1);
    nodes_.resize(n > 1 ? n - 1 : 1);
    arrivals_.resize(n > 1 ? n - 1 : 1);
    parent_.resize(nodes);
    sibling_.resize(nodes);
    boxes_.resize(n > 1 ? n - 1 : 1);
    height_.resize(n > 1 ? n - 1 : 1);
    status_.resize(2);
  }
  // Blocks for a refit in chunks: about the chunks of a balanced tree, whose
  // subtrees of at most kRefitChunkLeaves hold half that or more; a block
  // takes the next chunk past the grid where there are more.
  int refit_chunk_blocks() const { return 2 * ((n_ + lbvh_detail::kRefitChunkLeaves - 1) / lbvh_detail::kRefitChunkLeaves); }
  void status_host(int* v) {
    const auto host = status_.to_host();
    v[0] = host[0];
    v[1] = host[1];
  }

  Backend* backend_;
  int n_ = 0;
  typename Backend::template Buffer<Aabb> scene_, boxes_;
  typename Backend::template Buffer<std::uint32_t> codes_;
  typename Backend::template Buffer<unsigned> leaf_prim_;
  typename Backend::template Buffer<LbvhNode> nodes_;
  typename Backend::template Buffer<int> left_, right_, parent_, sibling_, range_end_, height_, status_;
  typename Backend::template Buffer<IndexRange> chunks_;  // BuildTopology::chunks
  typename Backend::template Buffer<int> chunk_count_;
  typename Backend::template Buffer<unsigned> arrivals_;  // RefitBoxes::arrivals
};

// Builds many trees at once in a set number of launches, whatever their
// count: each stage of build() as one launch over every tree's elements
// (lbvh_detail::EachTree), and one sort for all, of keys that put the
// tree's index above the Morton code. A batch's rebuild frames otherwise
// take a dozen launches a tree. Over finite boxes each tree comes out as its
// own build() would leave it, bit for bit: the sort is stable, so equal
// codes keep their primitives' order, as in a tree's own sort. It holds the addresses of the
// trees' buffers and of their primitive boxes: those must outlive it, and
// the trees must not be built with other primitive counts meanwhile.
template <class Backend>
class Lbvh<Backend>::BatchBuild {
 public:
  // trees[t] over counts[t] boxes at prim_boxes[t] (backend memory).
  BatchBuild(Backend& backend, const std::vector<Lbvh*>& trees, const std::vector<const Aabb*>& prim_boxes,
             const std::vector<int>& counts)
      : backend_(&backend), trees_(trees) {
    const std::size_t count = trees.size();
    if (prim_boxes.size() != count || counts.size() != count)
      throw InputError("tryon::Lbvh::BatchBuild: " + std::to_string(count) + " trees, " +
                       std::to_string(prim_boxes.size()) + " box arrays and " + std::to_string(counts.size()) +
                       " counts");
    std::int64_t total = 0;
    for (std::size_t t = 0; t < count; ++t) {
      if (counts[t] < 0)
        throw InputError("tryon::Lbvh::BatchBuild: tree " + std::to_string(t) + ": negative primitive count");
      if (trees[t] == nullptr || trees[t]->backend_ != &backend)
        throw InputError("tryon::Lbvh::BatchBuild: tree " + std::to_string(t) + " is null or on another backend");
      total += counts[t];
    }
    if (total > INT32_MAX)
      throw InputError("tryon::Lbvh::BatchBuild: " + std::to_string(total) +
                       " primitives in all, more than a launch indexes");
    total_ = static_cast<int>(total);
    while ((std::size_t{1} << tree_bits_) < count) ++tree_bits_;
    keys_.resize(static_cast<std::size_t>(total));
    values_.resize(static_cast<std::size_t>(total));
    parts_.resize(count * lbvh_detail::kSceneParts);

    std::vector<lbvh_detail::ScenePart> parts;
    std::vector<lbvh_detail::SceneMerge> merges;
    std::vector<lbvh_detail::MortonKeys<std::uint64_t>> keys;
    std::vector<lbvh_detail::SortedCodes> sorted;
    std::vector<lbvh_detail::BuildTopology> topologies;
    std::vector<Fill<int>> clear_status;
    std::vector<lbvh_detail::RefitBoxes> refits;
    int offset = 0;
    for (std::size_t t = 0; t < count; ++t) {
      Lbvh& tree = *trees[t];
      const int n = counts[t];
      tree.n_ = n;
      if (n > 0) tree.resize(n);
      const bool some = n > 0;
      Aabb* tree_parts = parts_.data() + t * lbvh_detail::kSceneParts;
      parts.push_back({prim_boxes[t], n, tree_parts});
      part_counts_.add(some ? lbvh_detail::kSceneParts : 0);
      merges.push_back({tree_parts, some ? tree.scene_.data() : nullptr});
      merge_counts_.add(some ? 1 : 0);
      keys.push_back({prim_boxes[t], some ? tree.scene_.data() : nullptr,
                      static_cast<std::uint64_t>(t) << lbvh_detail::kMortonBits, keys_.data() + offset,
                      values_.data() + offset, some ? tree.chunk_count_.data() : nullptr});
      sorted.push_back({keys_.data() + offset, values_.data() + offset, tree.codes_.data(), tree.leaf_prim_.data(),
                        tree.parent_.data(), tree.sibling_.data(), n});
      prim_counts_.add(n);
      topologies.push_back(tree.topology());
      internal_counts_.add(n > 1 ? n - 1 : 0);
      const Refit refit = some ? tree.refit_program(prim_boxes[t], true) : Refit{};
      clear_status.push_back(refit.clear_status);
      status_counts_.add(some ? refit.status_entries : 0);
      refits.push_back(refit.boxes);
      offset += n;
    }
    for (Counts* c : {&part_counts_, &merge_counts_, &prim_counts_, &internal_counts_, &status_counts_})
      c->offsets.upload(c->host);
    parts_stage_.upload(parts, part_counts_);
    merges_stage_.upload(merges, merge_counts_);
    keys_stage_.upload(keys, prim_counts_);
    sorted_stage_.upload(sorted, prim_counts_);
    topology_stage_.upload(topologies, internal_counts_);
    status_stage_.upload(clear_status, status_counts_);
    refit_stage_.upload(refits, prim_counts_);
  }
  BatchBuild(const BatchBuild&) = delete;  // its stages point at its counts
  BatchBuild& operator=(const BatchBuild&) = delete;

  // Enqueues every tree's build (no check: see Lbvh::status).
  void build() {
    Backend& be = *backend_;
    parts_stage_.run(be);
    merges_stage_.run(be);
    keys_stage_.run(be);
    be.sort_pairs(keys_.data(), values_.data(), static_cast<std::size_t>(total_), lbvh_detail::kMortonBits + tree_bits_);
    sorted_stage_.run(be);
    topology_stage_.run(be);
    status_stage_.run(be);
    refit_stage_.run(be);
  }
  int size() const { return static_cast<int>(trees_.size()); }

 private:
  // Each tree's element count in a stage, as offsets (lbvh_detail::EachTree).
  struct Counts {
    std::vector<int> host{0};
    typename Backend::template Buffer<int> offsets;
    void add(int elements) { host.push_back(host.back() + elements); }
    int total() const { return host.back(); }
  };
  // One stage of every tree as one launch: a functor a tree.
  template <class Stage>
  struct Stages {
    typename Backend::template Buffer<Stage> stages;
    const Counts* counts = nullptr;
    void upload(const std::vector<Stage>& host, const Counts& c) {
      stages.upload(host);
      counts = &c;
    }
    void run(Backend& be) const {
      if (counts->total() > 0)
        be.for_each(static_cast<std::size_t>(counts->total()),
                    lbvh_detail::EachTree<Stage>{stages.data(), counts->offsets.data(),
                                                 static_cast<int>(counts->host.size()) - 1});
    }
  };

  Backend* backend_;
  std::vector<Lbvh*> trees_;
  int tree_bits_ = 0;  // key bits above the Morton code, for the tree's index
  int total_ = 0;      // primitives of all the trees
  typename Backend::template Buffer<std::uint64_t> keys_;
  typename Backend::template Buffer<std::uint32_t> values_;
  typename Backend::template Buffer<Aabb> parts_;
  Counts part_counts_, merge_counts_, prim_counts_, internal_counts_, status_counts_;
  Stages<lbvh_detail::ScenePart> parts_stage_;
  Stages<lbvh_detail::SceneMerge> merges_stage_;
  Stages<lbvh_detail::MortonKeys<std::uint64_t>> keys_stage_;
  Stages<lbvh_detail::SortedCodes> sorted_stage_;
  Stages<lbvh_detail::BuildTopology> topology_stage_;
  Stages<Fill<int>> status_stage_;
  Stages<lbvh_detail::RefitBoxes> refit_stage_;
};

// The brute-force policy: same interface, every primitive is tested. The
// oracle for the LBVH in tests, and for the simulator's BVH policy.
template <class Backend>
class BruteForce {
 public:
  using View = BruteForceView;
  // Nothing to refit: the view reads the primitive boxes directly.
  struct Refit {
    TRYON_EXEC_TEMPLATE
    template <class Exec>
    TRYON_HD void run(Exec&) const {}
  };
  explicit BruteForce(Backend& backend) : backend_(&backend) {}
  // Lbvh::BatchBuild's interface; a build here launches nothing.
  class BatchBuild {
   public:
    BatchBuild(Backend&, const std::vector<BruteForce*>& trees, const std::vector<const Aabb*>& prim_boxes,
               const std::vector<int>& counts)
        : trees_(trees), prim_boxes_(prim_boxes), counts_(counts) {
      if (prim_boxes.size() != trees.size() || counts.size() != trees.size())
        throw InputError("tryon::BruteForce::BatchBuild: " + std::to_string(trees.size()) + " trees, " +
                         std::to_string(prim_boxes.size()) + " box arrays and " + std::to_string(counts.size()) +
                         " counts");
    }
    void build() {
      for (std::size_t t = 0; t < trees_.size(); ++t) trees_[t]->build(prim_boxes_[t], counts_[t]);
    }
    int size() const { return static_cast<int>(trees_.size()); }

   private:
    std::vector<BruteForce*> trees_;
    std::vector<const Aabb*> prim_boxes_;
    std::vector<int> counts_;
  };
  void build(const Aabb* prim_boxes, int n, bool = true) {
    prim_boxes_ = prim_boxes;
    n_ = n;
  }
  void refit(const Aabb* prim_boxes, int n, bool = true) { build(prim_boxes, n); }
  Refit refit_program(const Aabb*) const { return Refit{}; }
  View view() const { return View{prim_boxes_, n_}; }
  int size() const { return n_; }
  BvhStatus status() { return BvhStatus{}; }

 private:
  Backend* backend_;
  const Aabb* prim_boxes_ = nullptr;
  int n_ = 0;
};

}  // namespace tryon
