// tryon::cuda — the CUDA backend for any C++ compiler.
//
// This header holds no CUDA headers: a program built with plain g++ links the
// prebuilt tryon::cuda library and runs on the GPU. Every class here is an
// owning handle over the templates of the header-only library, instantiated
// with CudaBackend inside the library. Each throws tryon::BackendError when no
// CUDA device is usable or a CUDA call fails (the message names the call).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tryon/batch.hpp"
#include "tryon/bvh/lbvh.hpp"
#include "tryon/simulator.hpp"

namespace tryon {
namespace cuda {

// Whether a CUDA device is usable; if not, `reason` says why.
bool available(std::string* reason = nullptr);
// The name of the current device ("NVIDIA H100 80GB HBM3", ...); throws
// BackendError ("no usable CUDA device: ...") where none is.
std::string device_name();
// Device memory held by tryon's buffers (bytes), and a cap on it for the
// whole program (0: none, the default). Past the cap, or when cudaMalloc
// fails, the allocation throws tryon::BackendError saying "out of GPU memory".
std::size_t memory_in_use();
void set_memory_limit(std::size_t bytes);
// Threads a block of the per-element kernel launches, for the whole program:
// 0 (the default) chooses per launch (256, fewer for small launches, so that
// every multiprocessor gets work); otherwise a multiple of 32 up to 1024,
// else tryon::InputError. A simulator's frames keep the size that was in
// effect when their CUDA graphs were captured (its first frames). A tuning
// and measuring knob: results do not depend on it.
void set_threads_per_block(int threads);
int threads_per_block();
// Threads that answer one nearest-triangle query together (the contact
// candidates of a simulator's frames, Lbvh::nearest_triangles), for the
// whole program: 0 (the default) chooses per launch (8 or 4 threads for a
// small garment's queries, 1 for a large one's); otherwise 1, 4, 8, 16 or
// 32 threads of a warp; else tryon::InputError. A small garment's query
// stage lasts as long as its longest traversal of the tree; a group walks
// the tree's branches at once, which shortens it, at the price of more
// threads. Frames keep the value that was in effect when their CUDA graphs
// were captured. A tuning and measuring knob: results do not depend on it.
void set_query_lanes(int lanes);
int query_lanes();

// A copy of a tree built on the GPU, for checks against the CPU backend.
struct LbvhSnapshot {
  std::vector<std::uint32_t> codes;  // sorted Morton codes
  std::vector<unsigned> leaf_prim;
  std::vector<int> left, right, parent;
  std::vector<Aabb> boxes;      // the internal nodes' (or a lone leaf's)
  std::vector<LbvhNode> nodes;  // the internal nodes' records
  BvhStatus status;
};

// An LBVH over boxes that live on the GPU.
class Lbvh {
 public:
  Lbvh();
  ~Lbvh();
  Lbvh(const Lbvh&) = delete;
  Lbvh& operator=(const Lbvh&) = delete;

  // Uploads the boxes and builds (build) or refits the last topology (refit).
  void build(const std::vector<Aabb>& boxes);
  void refit(const std::vector<Aabb>& boxes);
  LbvhSnapshot snapshot() const;

  // Queries on the GPU. nearest_triangles: each point's nearest triangle of
  // the mesh (whose triangle boxes the tree was built on) within `radius`.
  std::vector<Nearest> nearest_triangles(const std::vector<Vec3>& vertices, const std::vector<Tri>& triangles,
                                         const std::vector<Vec3>& points, float radius) const;
  // For each query box, the overlapping primitives, up to `capacity` a query:
  // counts[q] is the true number, which exceeds capacity on overflow.
  void overlaps(const std::vector<Aabb>& queries, int capacity, std::vector<int>& counts,
                std::vector<int>& hits) const;

  // Median device time (CUDA events) of `repeats` builds or refits of the
  // boxes already on the GPU, after a warm-up.
  double time_build_ms(int repeats);
  double time_refit_ms(int repeats);
  // Median device time of nearest-triangle queries (the points and mesh
  // uploaded first, not timed).
  double time_nearest_ms(const std::vector<Vec3>& vertices, const std::vector<Tri>& triangles,
                         const std::vector<Vec3>& points, float radius, int repeats);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The simulator on the GPU. Integrator: tryon::Verlet or tryon::Xpbd. BVH:
// tryon::Lbvh or tryon::BruteForce. Same interface as tryon::Simulator.
template <class Integrator, template <class> class BVH = tryon::Lbvh>
class Simulator {
 public:
  Simulator(const Garment& garment, const Body& body, const SimParams& params);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  void step(const MatrixX3f& body_k);
  void step_skinned(const std::vector<JointTransform>& joints);
  MatrixX3f body_positions() const;
  const MeshReport& garment_report() const;
  const MeshReport& body_report() const;
  const FrameStats& stats();
  MatrixX3f positions() const;
  // Device pointer to N packed xyz floats, valid until the next step().
  const float* positions_view() const;
  int num_vertices() const;
  int frame() const;
  std::vector<int> feature_point_triangles() const;
  std::vector<int> contact_triangles() const;
  std::vector<float> signed_distances();
  QualityMetrics measure();
  // Waits for the queued work of the frame (for timing from the host).
  void synchronize();
  // The path the cloth stages take: fused or multi_kernel (SimParams::frame_path).
  FramePath frame_path() const;
  // The blocks of the cluster that runs the fused path (0 on multi_kernel):
  // the largest the device runs, up to 16 or TRYON_CUDA_CLUSTER_BLOCKS.
  int cluster_blocks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Many (garment, body) pairs on the GPU: tryon::BatchSimulator with
// CudaBackend. Pair i is read through the accessors taking i.
template <class Integrator>
class BatchSimulator {
 public:
  BatchSimulator(const std::vector<Garment>& garments, const std::vector<Body>& bodies, const SimParams& params);
  ~BatchSimulator();
  BatchSimulator(const BatchSimulator&) = delete;
  BatchSimulator& operator=(const BatchSimulator&) = delete;

  int size() const;
  // The copies of garment and of body tables the batch holds
  // (tryon::BatchSimulator::garment_tables, body_tables).
  int garment_tables() const;
  int body_tables() const;
  // Whether a frame of the batch is one launch a stage (else pair by pair).
  bool fused() const;
  // Tuning of the fused kernel (tryon::BatchSimulator::set_blocks_per_sm).
  int set_blocks_per_sm(int blocks);
  void step(const std::vector<MatrixX3f>& bodies_k);
  void step_skinned(const std::vector<std::vector<JointTransform>>& joints);
  MatrixX3f positions(int i) const;
  std::vector<int> feature_point_triangles(int i) const;
  std::vector<int> contact_triangles(int i) const;
  const FrameStats& stats(int i);
  // Every pair's counts of the last frame, in one launch
  // (tryon::BatchSimulator::counts).
  const std::vector<FrameCounts>& counts();
  QualityMetrics measure(int i);
  // Device time of the last fused frame of the whole batch (synchronizes).
  double last_frame_ms();
  void synchronize();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class BatchSimulator<Verlet>;
extern template class BatchSimulator<Xpbd>;
extern template class Simulator<Verlet, tryon::Lbvh>;
extern template class Simulator<Xpbd, tryon::Lbvh>;
extern template class Simulator<Verlet, tryon::BruteForce>;
extern template class Simulator<Xpbd, tryon::BruteForce>;

}  // namespace cuda
}  // namespace tryon
