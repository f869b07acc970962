// The CUDA backend. Included only by the library's own .cu files: users reach
// the GPU through tryon/cuda.hpp, whose interface holds no CUDA headers.
#pragma once

#include <cuda_runtime.h>

#include <cooperative_groups.h>

#include <cub/block/block_reduce.cuh>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <algorithm>
#include <atomic>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tryon/cloth/frame.hpp"
#include "tryon/error.hpp"

namespace tryon {

// Every CUDA call goes through this: a failure names the call and the error.
inline void cuda_check(cudaError_t status, const char* what) {
  if (status != cudaSuccess) {
    const std::string message = std::string("tryon: CUDA call failed: ") + what + ": " + cudaGetErrorName(status) +
                                " (" + cudaGetErrorString(status) + ")";
    if (status == cudaErrorMemoryAllocation) throw BackendError(message + " [out of GPU memory]");
    throw BackendError(message);
  }
}
#define TRYON_CUDA_CHECK(call) ::tryon::cuda_check((call), #call)

namespace cuda_detail {
// Device memory held by the backend's buffers, and an optional cap on it (0:
// none), shared by every simulator and tree of the program.
struct MemoryAccount {
  std::atomic<std::size_t> in_use{0}, limit{0};
};
inline MemoryAccount& memory_account() {
  static MemoryAccount account;
  return account;
}
// Threads a block for the per-element launches (0: chosen per launch), for
// the whole program: tryon::cuda::set_threads_per_block.
inline std::atomic<int>& threads_per_block_setting() {
  static std::atomic<int> threads{0};
  return threads;
}
// Whether a CUDA device can be used; if not, `reason` says why. A failed
// probe's error is cleared, so that later calls do not report it.
inline bool probe_device(std::string* reason) {
  int count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  if (status == cudaSuccess && count > 0) return true;
  cudaGetLastError();
  if (reason) *reason = status == cudaSuccess ? "no CUDA device found" : cudaGetErrorString(status);
  return false;
}
// Throws BackendError("tryon: no usable CUDA device: <why>") unless one is.
inline void require_device() {
  std::string why;
  if (!probe_device(&why)) throw BackendError("tryon: no usable CUDA device: " + why);
}
inline void* allocate(std::size_t bytes) {
  MemoryAccount& m = memory_account();
  const std::size_t limit = m.limit.load(), used = m.in_use.load();
  if (limit > 0 && used + bytes > limit)
    throw BackendError("tryon: out of GPU memory: " + std::to_string(bytes) + " more bytes would exceed the limit of " +
                       std::to_string(limit) + " set by tryon::cuda::set_memory_limit (" + std::to_string(used) +
                       " in use)");
  void* p = nullptr;
  cuda_check(cudaMalloc(&p, bytes), ("cudaMalloc of " + std::to_string(bytes) + " bytes").c_str());
  m.in_use += bytes;
  return p;
}
inline void release(void* p, std::size_t bytes) {
  if (!p) return;
  cudaFree(p);  // no check: called from destructors
  memory_account().in_use -= bytes;
}

template <class F>
__global__ void for_each_kernel(int n, F f) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}
template <class F>
__global__ void for_each_offset_kernel(int begin, int n, F f) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) f(begin + i);
}

// CudaBackend::reduce_segments: block (s, c) reduces chunk c of segment s
// into partial[s * gridDim.y + c]; a second pass (FoldChunks) adds a
// segment's chunks where it has more than one.
constexpr int kSegmentThreads = 256, kSegmentChunk = 16 * kSegmentThreads;
template <class T, class F, class Op>
__global__ void __launch_bounds__(kSegmentThreads)
    reduce_segment_chunks_kernel(const int* offsets, F value, T init, Op op, T* partial) {
  using Reduce = cub::BlockReduce<T, kSegmentThreads>;
  __shared__ typename Reduce::TempStorage temp;
  const int s = static_cast<int>(blockIdx.x), c = static_cast<int>(blockIdx.y);
  const int n = offsets[s + 1] - offsets[s];
  const int begin = c * kSegmentChunk, end = min(n, begin + kSegmentChunk);
  T acc = init;
  for (int j = begin + static_cast<int>(threadIdx.x); j < end; j += kSegmentThreads) acc = op(acc, value(s, j));
  const T chunk = Reduce(temp).Reduce(acc, op);
  if (threadIdx.x == 0) partial[static_cast<std::size_t>(s) * gridDim.y + c] = chunk;
}
template <class T, class Op>
struct FoldChunks {
  const T* partial;
  int chunks;
  T init;
  Op op;
  T* out;
  __device__ void operator()(int s) const {
    T acc = init;
    for (int c = 0; c < chunks; ++c) acc = op(acc, partial[static_cast<std::size_t>(s) * chunks + c]);
    out[s] = acc;
  }
};

// A function's chunks (tryon::UsesChunks), one block each: chunk c of
// f.chunks() is the elements f.chunk(c), each with a zeroed F::ChunkSlot in
// shared memory; a block takes the next chunk past the grid where there are
// more.
template <class Slot>
struct BlockChunk {
  static constexpr bool has_slots = true;
  int begin, end;  // the block's elements
  Slot* slots;
  __device__ bool holds(int lo, int hi) const { return lo >= begin && hi < end; }
  __device__ Slot& slot(int element) const { return slots[element - begin]; }
};
template <class F>
__global__ void __launch_bounds__(F::chunk_size) for_each_chunks_kernel(F f) {
  using Slot = typename F::ChunkSlot;
  static_assert(sizeof(Slot) % sizeof(unsigned) == 0, "for_each_chunks_kernel: slots of whole words");
  constexpr int words = F::chunk_size * static_cast<int>(sizeof(Slot) / sizeof(unsigned));
  __shared__ alignas(16) unsigned raw[words];
  const int chunks = f.chunks();
  for (int c = blockIdx.x; c < chunks; c += gridDim.x) {
    for (int k = threadIdx.x; k < words; k += blockDim.x) raw[k] = 0u;
    __syncthreads();
    const IndexRange chunk = f.chunk(c);
    const int i = chunk.begin + static_cast<int>(threadIdx.x);
    if (i < chunk.end) f(i, BlockChunk<Slot>{chunk.begin, chunk.end, reinterpret_cast<Slot*>(raw)});
    __syncthreads();  // before the slots are zeroed for the next chunk
  }
}

// Threads that answer one nearest query together (CudaBackend::for_each_lanes),
// for the whole program (0: chosen per launch): tryon::cuda::set_query_lanes.
inline std::atomic<int>& query_lanes_setting() {
  static std::atomic<int> lanes{0};
  return lanes;
}

// G threads of one warp as a group of lanes (tryon::OneLane says what a
// group provides): they run one element's function together, with the
// warp's own instructions on the group's mask (with cooperative_groups'
// tile, the SASS of the 7K skirt's first query kernel was 1,688
// instructions, against 1,608: a branchy nth_lane, more checks). The
// minimum is a butterfly of shuffles, which serves the warp's groups at
// once: __reduce_min_sync on a group's mask runs them one after another
// (WARPSYNC.EXCLUSIVE), and run 41 measured it slower (the dress's Jacobi
// frame by 1.8 %; docs/gpu-fast-path-runs.md).
template <int G>
struct TileLanes {
  static_assert(G >= 2 && G <= 32 && (G & (G - 1)) == 0, "TileLanes: 2, 4, 8, 16 or 32 lanes");
  static constexpr int size = G;
  static constexpr unsigned all = G == 32 ? 0xffffffffu : (1u << G) - 1u;
  int lane;       // this thread's rank in the group
  int first;      // the group's first lane in its warp
  unsigned mask;  // the group's lanes in the warp
  // The group of thread `t` of a block (a block a multiple of G threads:
  // the groups never straddle a warp).
  __device__ explicit TileLanes(int t)
      : lane(t & (G - 1)), first(t & 31 & ~(G - 1)), mask(all << (t & 31 & ~(G - 1))) {}
  __device__ int rank() const { return lane; }
  __device__ void sync() const { __syncwarp(mask); }
  __device__ void round() const {}
  __device__ unsigned ballot(bool b) const { return (__ballot_sync(mask, b) >> first) & all; }
  __device__ int count(unsigned m) const { return __popc(m); }
  __device__ int count_below(unsigned m) const { return __popc(m & ((1u << lane) - 1u)); }
  __device__ int nth_lane(unsigned m, int n) const {
    // Clear the n lowest set bits (n < G), predicated rather than a loop.
#pragma unroll
    for (int k = 0; k < G - 1; ++k)
      if (k < n) m &= m - 1u;
    return __ffs(static_cast<int>(m)) - 1;
  }
  template <class T>
  __device__ T shuffle(T value, int from) const {
    return __shfl_sync(mask, value, from, G);
  }
  __device__ unsigned min(unsigned value) const { return butterfly_min(value); }  // the 32-bit one
  __device__ unsigned long long min(unsigned long long value) const { return butterfly_min(value); }

 private:
  template <class T>
  __device__ T butterfly_min(T value) const {
    for (int offset = G / 2; offset > 0; offset /= 2) {
      const T other = __shfl_xor_sync(mask, value, offset, G);
      value = other < value ? other : value;
    }
    return value;
  }
};

// Element i on the G threads of group i: n * G threads, a block a multiple of G.
template <int G, class F>
__global__ void for_each_lanes_kernel(int n, F f) {
  const int i = static_cast<int>((blockIdx.x * blockDim.x + threadIdx.x) / G);
  if (i < n) f(i, TileLanes<G>(static_cast<int>(threadIdx.x)));  // the same for a group's threads
}

// Consecutive small groups of CudaBackend::for_each_group, run by one block
// with a barrier between them (one launch instead of one a group).
constexpr int kGroupRunThreads = 1024;
struct GroupRun {
  static constexpr int kMaxGroups = 32;
  int count;                    // groups in the run
  int offsets[kMaxGroups + 1];  // group g is [offsets[g], offsets[g+1])
};
template <class F>
__global__ void __launch_bounds__(kGroupRunThreads) for_each_group_run_kernel(GroupRun run, F f) {
  for (int g = 0; g < run.count; ++g) {
    for (int i = run.offsets[g] + threadIdx.x; i < run.offsets[g + 1]; i += blockDim.x) f(i);
    __syncthreads();  // the next group reads what this one wrote
  }
}
// ---------------------------------------------------------------- fused paths
// Both run a program of tryon/cloth/frame.hpp in one kernel, every stage as
// a strided loop with a barrier after it. A vertex i is always handled by
// the same thread, so per-vertex state (x_prev, candidates) needs no barrier
// of its own; the barriers order the stages that read other vertices
// (constraints, body normals) and make their writes visible.
//  - one block a program (batches): BlockExec, __syncthreads(), the
//    positions in shared memory;
//  - one thread-block cluster a program (a single garment): ClusterExec, the
//    cluster's hardware barrier, the positions in global memory (the
//    barrier's acquire and release order them across the cluster's blocks).
constexpr int kFusedThreads = 512;
// The batch kernel's block: 1,024 threads at one block a multiprocessor,
// 512 at two. Either way a multiprocessor runs 1,024 threads at 64
// registers each; one block leaves to L1 the shared memory that a second
// garment's positions would take, and measured faster (run 60 in
// docs/gpu-fast-path-runs.md).
constexpr int fused_block_threads(int blocks_per_sm) { return blocks_per_sm == 1 ? 1024 : kFusedThreads; }

struct BlockExec {
  static constexpr bool has_second_stream = false;
  template <class F>
  __device__ void for_each(int n, const F& f) {
    for (int i = threadIdx.x; i < n; i += blockDim.x) f(i);
    __syncthreads();
  }
  template <class F>
  __device__ void for_each_colour(const int* offsets, int colours, const F& f) {
    for (int c = 0; c < colours; ++c) {
      const int end = offsets[c + 1];
      for (int i = offsets[c] + threadIdx.x; i < end; i += blockDim.x) f(i);
      __syncthreads();
    }
  }
  // One after the other: a block has no second stream.
  template <class Side, class Main>
  __device__ void fork_join(const Side& side, const Main& main) {
    side(*this);
    main(*this);
  }
};

struct ClusterExec {
  static constexpr bool has_second_stream = false;
  int rank, threads;  // this thread's index in the cluster, and the cluster's threads
  __device__ static void barrier() { cooperative_groups::this_cluster().sync(); }
  template <class F>
  __device__ void for_each(int n, const F& f) {
    for (int i = rank; i < n; i += threads) f(i);
    barrier();
  }
  template <class F>
  __device__ void for_each_colour(const int* offsets, int colours, const F& f) {
    for (int c = 0; c < colours; ++c) {
      const int end = offsets[c + 1];
      for (int i = offsets[c] + rank; i < end; i += threads) f(i);
      barrier();
    }
  }
  // One after the other, as BlockExec.
  template <class Side, class Main>
  __device__ void fork_join(const Side& side, const Main& main) {
    side(*this);
    main(*this);
  }
};

// Block b runs programs[b]; the cloth phase keeps the positions in dynamic
// shared memory (num_vertices() of them). MinBlocks: blocks a multiprocessor
// must hold, 1 or 2, each of fused_block_threads(MinBlocks) threads. S: the
// solver the programs use; a kernel a solver spills fewer registers than
// one for both. The programs are not written while the kernel runs:
// __restrict__ lets their fields be loaded where each stage uses them,
// instead of held in registers (or spilled) across the stages (run 71).
template <class Program, int MinBlocks, SolverStages S>
__global__ void __launch_bounds__(fused_block_threads(MinBlocks), MinBlocks)
    fused_kernel(const Program* __restrict__ programs, int phases) {
  extern __shared__ float fused_shared[];
  Vec3* x_fast = reinterpret_cast<Vec3*>(fused_shared);
  const Program& p = programs[blockIdx.x];
  const bool cloth = (phases & kFusedCloth) != 0;
  const int n = p.num_vertices();
  Vec3* x = p.positions();
  if (cloth) {
    for (int i = threadIdx.x; i < n; i += blockDim.x) x_fast[i] = x[i];
    __syncthreads();
  }
  BlockExec ex;
  p.template run<S>(ex, phases, x_fast);
  if (cloth)
    for (int i = threadIdx.x; i < n; i += blockDim.x) x[i] = x_fast[i];
}

// The cluster runs *program (one per launch).
template <class Program, SolverStages S>
__global__ void __launch_bounds__(kFusedThreads) cluster_kernel(const Program* program, int phases) {
  const cooperative_groups::cluster_group cluster = cooperative_groups::this_cluster();
  ClusterExec ex{static_cast<int>(cluster.block_rank() * blockDim.x + threadIdx.x),
                 static_cast<int>(cluster.num_blocks() * blockDim.x)};
  program->template run<S>(ex, phases, program->positions());
}

// The kernels for a solver (jacobi: Solver::jacobi).
template <class Program, int MinBlocks>
auto fused_kernel_for(bool jacobi) {
  return jacobi ? fused_kernel<Program, MinBlocks, SolverStages::jacobi>
                : fused_kernel<Program, MinBlocks, SolverStages::gauss_seidel>;
}
template <class Program>
auto cluster_kernel_for(bool jacobi) {
  return jacobi ? cluster_kernel<Program, SolverStages::jacobi> : cluster_kernel<Program, SolverStages::gauss_seidel>;
}
}  // namespace cuda_detail

class CudaBackend {
 public:
  static constexpr const char* name = "cuda";
  static constexpr bool is_device = true;
  static constexpr bool has_fused_path = true;  // see SimParams::frame_path

  template <class T>
  class Buffer {
   public:
    Buffer() = default;
    explicit Buffer(std::size_t n) { resize(n); }
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    Buffer(Buffer&& o) noexcept : ptr_(o.ptr_), size_(o.size_), capacity_(o.capacity_) {
      o.ptr_ = nullptr;
      o.size_ = o.capacity_ = 0;
    }
    Buffer& operator=(Buffer&& o) noexcept {
      std::swap(ptr_, o.ptr_);
      std::swap(size_, o.size_);
      std::swap(capacity_, o.capacity_);
      return *this;
    }
    ~Buffer() { cuda_detail::release(ptr_, capacity_ * sizeof(T)); }
    // Grows only; shrinking keeps the allocation so that per-frame resizes are free.
    void resize(std::size_t n) {
      if (n > capacity_) {
        if (n > SIZE_MAX / sizeof(T)) throw BackendError("tryon: buffer of " + std::to_string(n) + " elements is too large");
        T* fresh = static_cast<T*>(cuda_detail::allocate(n * sizeof(T)));
        if (ptr_) {
          if (size_) {
            const cudaError_t copied = cudaMemcpy(fresh, ptr_, size_ * sizeof(T), cudaMemcpyDeviceToDevice);
            if (copied != cudaSuccess) cuda_detail::release(fresh, n * sizeof(T));
            TRYON_CUDA_CHECK(copied);
          }
          cuda_detail::release(ptr_, capacity_ * sizeof(T));
        }
        ptr_ = fresh;
        capacity_ = n;
      }
      size_ = n;
    }
    std::size_t size() const { return size_; }
    T* data() { return ptr_; }
    const T* data() const { return ptr_; }
    void upload(const T* host, std::size_t n) {
      resize(n);
      if (n) TRYON_CUDA_CHECK(cudaMemcpy(ptr_, host, n * sizeof(T), cudaMemcpyHostToDevice));
    }
    void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
    void download(T* host, std::size_t n) const {
      if (n > size_) throw Error("tryon: download of more elements than the buffer holds");
      if (n) TRYON_CUDA_CHECK(cudaMemcpy(host, ptr_, n * sizeof(T), cudaMemcpyDeviceToHost));
    }
    std::vector<T> to_host() const {
      std::vector<T> out(size_);
      download(out.data(), size_);
      return out;
    }

   private:
    T* ptr_ = nullptr;
    std::size_t size_ = 0, capacity_ = 0;
  };

  CudaBackend() {
    cuda_detail::require_device();
    // A blocking stream: synchronous copies on the legacy stream order after its work.
    TRYON_CUDA_CHECK(cudaStreamCreate(&lane_.stream));
    int device = 0, shared = 0;
    TRYON_CUDA_CHECK(cudaGetDevice(&device));
    TRYON_CUDA_CHECK(cudaDeviceGetAttribute(&shared, cudaDevAttrMaxSharedMemoryPerBlockOptin, device));
    TRYON_CUDA_CHECK(cudaDeviceGetAttribute(&multiprocessors_, cudaDevAttrMultiProcessorCount, device));
    // The fused kernels declare no shared variables of their own: all of it
    // is the garment's.
    fused_shared_limit_ = static_cast<std::size_t>(shared);
  }
  CudaBackend(const CudaBackend&) = delete;
  CudaBackend& operator=(const CudaBackend&) = delete;
  ~CudaBackend() {
    if (staging_event_) cudaEventDestroy(staging_event_);
    if (staging_) cudaFreeHost(staging_);
    if (fork_event_) cudaEventDestroy(fork_event_);
    if (join_event_) cudaEventDestroy(join_event_);
    if (side_.stream) cudaStreamDestroy(side_.stream);
    if (lane_.stream) cudaStreamDestroy(lane_.stream);
  }

  cudaStream_t stream() const { return lane_.stream; }

  // Threads a block for a launch over n elements: 256, halved down to 64
  // while the launch would not give every multiprocessor a block. A small
  // garment's stages are bound by the latency of each thread's chain of
  // loads, so spreading their warps over more multiprocessors (more L1
  // bandwidth and more loads in flight) shortens them.
  int threads_for(std::size_t n) const {
    const int fixed = cuda_detail::threads_per_block_setting().load();
    if (fixed > 0) return fixed;
    int block = 256;
    while (block > 64 && (n + block - 1) / block < static_cast<std::size_t>(multiprocessors_)) block /= 2;
    return block;
  }

  template <class F>
  void for_each(std::size_t n, const F& f) {
    if (n == 0) return;
    if constexpr (uses_chunks_v<F>) {  // f's chunks cover [0, n)
      if (f.chunked()) {
        cuda_detail::for_each_chunks_kernel<<<f.chunk_blocks, F::chunk_size, 0, lane_.stream>>>(f);
        TRYON_CUDA_CHECK(cudaGetLastError());
        return;
      }
    }
    const int block = threads_for(n);
    const int grid = static_cast<int>((n + block - 1) / block);
    cuda_detail::for_each_kernel<<<grid, block, 0, lane_.stream>>>(static_cast<int>(n), f);
    TRYON_CUDA_CHECK(cudaGetLastError());
  }

  // Threads a group for a launch of n queries: 8, or 4, while the launch
  // keeps to 512 threads a multiprocessor, else 1. Below that, a launch's
  // time is its longest traversal, which a group shortens; above it, the
  // threads a group leaves idle cost more than it saves (run 30, H200: best
  // at 8 for 7,168 queries, at 4 for 15,656, at 1 for 100,000 and 1M).
  int lanes_for(std::size_t n) const {
    const int fixed = cuda_detail::query_lanes_setting().load();
    if (fixed > 0) return fixed;
    const std::size_t budget = static_cast<std::size_t>(multiprocessors_) * 512;
    for (int lanes : {8, 4})
      if (n * lanes <= budget) return lanes;
    return 1;
  }

  // Runs f(i, lanes) for i in [0, n), each on a group of lanes_for(n)
  // threads of a warp (TileLanes), or f(i) where that is 1: for functions
  // whose work a group shares (uses_lanes_v).
  template <class F>
  void for_each_lanes(std::size_t n, const F& f) {
    switch (lanes_for(n)) {
      case 4: return for_each_lanes_of<4>(n, f);
      case 8: return for_each_lanes_of<8>(n, f);
      case 16: return for_each_lanes_of<16>(n, f);
      case 32: return for_each_lanes_of<32>(n, f);
      default: return for_each(n, f);
    }
  }

  // Runs f(i) for the groups [offsets[g], offsets[g+1]) one after the other,
  // each group in parallel: a launch per group, except that two or more
  // consecutive groups small enough for one block's threads (a garment's
  // last constraint colours, at its few vertices of the highest degree)
  // share one launch of one block, which runs them in order with a barrier
  // between them: a launch costs more than such a group's work.
  template <class F>
  void for_each_group(const std::vector<int>& offsets, const F& f) {
    const int fixed = cuda_detail::threads_per_block_setting().load();
    const int run_threads = fixed > 0 ? fixed : cuda_detail::kGroupRunThreads;
    const int groups = static_cast<int>(offsets.size()) - 1;
    auto size = [&](int g) { return offsets[g + 1] - offsets[g]; };
    for (int g = 0; g < groups;) {
      int end = g;
      while (end < groups && end - g < cuda_detail::GroupRun::kMaxGroups && size(end) <= run_threads) ++end;
      if (end - g >= 2) {
        cuda_detail::GroupRun run{end - g, {}};
        for (int k = 0; k <= run.count; ++k) run.offsets[k] = offsets[g + k];
        cuda_detail::for_each_group_run_kernel<<<1, run_threads, 0, lane_.stream>>>(run, f);
        TRYON_CUDA_CHECK(cudaGetLastError());
        g = end;
        continue;
      }
      const int n = size(g);
      if (n > 0) {
        const int block = threads_for(static_cast<std::size_t>(n));
        cuda_detail::for_each_offset_kernel<<<(n + block - 1) / block, block, 0, lane_.stream>>>(offsets[g], n, f);
        TRYON_CUDA_CHECK(cudaGetLastError());
      }
      ++g;
    }
  }

  template <class T>
  void fill(T* dst, std::size_t n, T value) {
    for_each(n, Fill<T>{dst, value});
  }

  template <class T>
  void copy(T* dst, const T* src, std::size_t n) {
    if (n) TRYON_CUDA_CHECK(cudaMemcpyAsync(dst, src, n * sizeof(T), cudaMemcpyDeviceToDevice, lane_.stream));
  }

  // Host memory to device memory, in stream order, without waiting for the
  // copy: `host` is copied into a pinned staging buffer first, so it may
  // change once the call returns. Waits only until the previous upload's
  // copy has left the staging buffer.
  template <class T>
  void upload_async(T* dst, const T* host, std::size_t n) {
    if (n == 0) return;
    const std::size_t bytes = n * sizeof(T);
    if (staging_event_) TRYON_CUDA_CHECK(cudaEventSynchronize(staging_event_));
    else TRYON_CUDA_CHECK(cudaEventCreateWithFlags(&staging_event_, cudaEventDisableTiming));
    if (bytes > staging_bytes_) {
      if (staging_) TRYON_CUDA_CHECK(cudaFreeHost(staging_));
      staging_ = nullptr;
      staging_bytes_ = 0;
      TRYON_CUDA_CHECK(cudaMallocHost(&staging_, bytes));
      staging_bytes_ = bytes;
    }
    std::memcpy(staging_, host, bytes);
    TRYON_CUDA_CHECK(cudaMemcpyAsync(dst, staging_, bytes, cudaMemcpyHostToDevice, lane_.stream));
    TRYON_CUDA_CHECK(cudaEventRecord(staging_event_, lane_.stream));
  }

  // The batch's fused path (cuda_detail::fused_kernel): the shared memory
  // a block may hold, and the launch of `count` programs, one block each.
  std::size_t fused_shared_limit() const { return fused_shared_limit_; }
  // jacobi: the programs' solver is Solver::jacobi (each solver has its kernels).
  template <class Program>
  void prepare_fused(std::size_t shared_bytes, bool jacobi) {
    if (shared_bytes > fused_shared_limit_)
      throw BackendError("tryon: the fused path needs " + std::to_string(shared_bytes) +
                         " bytes of shared memory a block; the device allows " + std::to_string(fused_shared_limit_));
    const int limit = static_cast<int>(fused_shared_limit_);
    TRYON_CUDA_CHECK(cudaFuncSetAttribute(cuda_detail::fused_kernel_for<Program, 1>(jacobi),
                                          cudaFuncAttributeMaxDynamicSharedMemorySize, limit));
    TRYON_CUDA_CHECK(cudaFuncSetAttribute(cuda_detail::fused_kernel_for<Program, 2>(jacobi),
                                          cudaFuncAttributeMaxDynamicSharedMemorySize, limit));
  }
  // blocks_per_sm: 1 or 2 (see fused_kernel); 2 needs two blocks' shared memory on one multiprocessor.
  template <class Program>
  void run_fused(const Program* programs, int count, int phases, std::size_t shared_bytes, int blocks_per_sm,
                 bool jacobi) {
    if (count == 0) return;
    const auto kernel = blocks_per_sm == 2 ? cuda_detail::fused_kernel_for<Program, 2>(jacobi)
                                           : cuda_detail::fused_kernel_for<Program, 1>(jacobi);
    kernel<<<count, cuda_detail::fused_block_threads(blocks_per_sm == 2 ? 2 : 1), shared_bytes, lane_.stream>>>(
        programs, phases);
    TRYON_CUDA_CHECK(cudaGetLastError());
  }

  // A single garment's fused path (cuda_detail::cluster_kernel): the
  // largest cluster the device runs, up to 16 blocks or the cap that
  // TRYON_CUDA_CLUSTER_BLOCKS sets (1 to 16), found once a simulator.
  template <class Program>
  int prepare_cluster(bool jacobi) {
    const int cap = max_cluster_blocks();
    auto kernel = cuda_detail::cluster_kernel_for<Program>(jacobi);
    if (cap > 8)  // sizes above 8 are non-portable: the kernel must opt in
      TRYON_CUDA_CHECK(cudaFuncSetAttribute(kernel, cudaFuncAttributeNonPortableClusterSizeAllowed, 1));
    cudaLaunchConfig_t config = {};
    config.gridDim = dim3(static_cast<unsigned>(cap));
    config.blockDim = dim3(cuda_detail::kFusedThreads);
    int blocks = 0;
    TRYON_CUDA_CHECK(cudaOccupancyMaxPotentialClusterSize(&blocks, kernel, &config));
    if (blocks < 1) throw BackendError("tryon: the device runs no thread-block cluster of the fused kernel");
    return std::min(blocks, cap);
  }
  // The cluster path's cap on its size: TRYON_CUDA_CLUSTER_BLOCKS, else 16.
  static int max_cluster_blocks() {
    const char* v = std::getenv("TRYON_CUDA_CLUSTER_BLOCKS");
    if (!v || !*v) return 16;
    char* end = nullptr;
    const long blocks = std::strtol(v, &end, 10);
    if (*end != '\0' || blocks < 1 || blocks > 16)
      throw InputError(std::string("TRYON_CUDA_CLUSTER_BLOCKS=") + v + " is not a whole number from 1 to 16");
    return static_cast<int>(blocks);
  }
  template <class Program>
  void run_cluster(const Program* program, int phases, int cluster_blocks, bool jacobi) {
    cudaLaunchAttribute attribute[1];
    attribute[0].id = cudaLaunchAttributeClusterDimension;
    attribute[0].val.clusterDim.x = static_cast<unsigned>(cluster_blocks);
    attribute[0].val.clusterDim.y = 1;
    attribute[0].val.clusterDim.z = 1;
    cudaLaunchConfig_t config = {};
    config.gridDim = dim3(static_cast<unsigned>(cluster_blocks));
    config.blockDim = dim3(cuda_detail::kFusedThreads);
    config.stream = lane_.stream;
    config.attrs = attribute;
    config.numAttrs = 1;
    TRYON_CUDA_CHECK(cudaLaunchKernelEx(&config, cuda_detail::cluster_kernel_for<Program>(jacobi), program, phases));
  }

  // Stable radix sort of (key, value) pairs on bits [0, key_bits), in place;
  // keys of 32 or 64 bits.
  template <class Key>
  void sort_pairs(Key* keys, std::uint32_t* values, std::size_t n, int key_bits = 8 * static_cast<int>(sizeof(Key))) {
    static_assert(std::is_same<Key, std::uint32_t>::value || std::is_same<Key, std::uint64_t>::value,
                  "sort_pairs: 32- or 64-bit unsigned keys");
    if (n < 2) return;
    Buffer<Key>& scratch_keys = lane_.keys_of(keys);
    grow_scratch(scratch_keys, n);
    grow_scratch(lane_.values, n);
    cub::DoubleBuffer<Key> k(keys, scratch_keys.data());
    cub::DoubleBuffer<std::uint32_t> v(values, lane_.values.data());
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(
        cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, static_cast<int>(n), 0, key_bits, lane_.stream));
    grow_scratch(lane_.temp, bytes);
    TRYON_CUDA_CHECK(
        cub::DeviceRadixSort::SortPairs(lane_.temp.data(), bytes, k, v, static_cast<int>(n), 0, key_bits,
                                        lane_.stream));
    if (k.Current() != keys) {
      copy(keys, k.Current(), n);
      copy(values, v.Current(), n);
    }
  }

  template <class T>
  void exclusive_scan(const T* in, T* out, std::size_t n) {
    if (n == 0) return;
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, bytes, in, out, static_cast<int>(n), lane_.stream));
    grow_scratch(lane_.temp, bytes);
    TRYON_CUDA_CHECK(
        cub::DeviceScan::ExclusiveSum(lane_.temp.data(), bytes, in, out, static_cast<int>(n), lane_.stream));
  }

  // *out = op over init and in[0..n); out is device memory, so nothing synchronizes.
  template <class T, class Op>
  void reduce(const T* in, std::size_t n, T init, Op op, T* out) {
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, in, out, static_cast<int>(n), op, init, lane_.stream));
    grow_scratch(lane_.temp, bytes);
    TRYON_CUDA_CHECK(
        cub::DeviceReduce::Reduce(lane_.temp.data(), bytes, in, out, static_cast<int>(n), op, init, lane_.stream));
  }

  // out[s] = op over init and value(s, j) for j in [0, offsets[s + 1] -
  // offsets[s]) (offsets and out device memory; init is op's identity;
  // `largest` is the largest segment's size). One launch for all the
  // segments, a second where a segment spans more than one block's chunk.
  template <class T, class F, class Op>
  void reduce_segments(const int* offsets, int segments, int largest, const F& value, T init, Op op, T* out) {
    if (segments <= 0) return;
    const int chunks = std::max(1, (largest + cuda_detail::kSegmentChunk - 1) / cuda_detail::kSegmentChunk);
    if (chunks > 65535)
      throw InputError("reduce_segments: a segment of " + std::to_string(largest) + " elements exceeds the " +
                       std::to_string(65535 * cuda_detail::kSegmentChunk) + " one launch reduces");
    T* partial = out;
    if (chunks > 1) {
      grow_scratch(lane_.temp, static_cast<std::size_t>(segments) * chunks * sizeof(T));
      partial = reinterpret_cast<T*>(lane_.temp.data());
    }
    const dim3 grid(static_cast<unsigned>(segments), static_cast<unsigned>(chunks));
    cuda_detail::reduce_segment_chunks_kernel<<<grid, cuda_detail::kSegmentThreads, 0, lane_.stream>>>(
        offsets, value, init, op, partial);
    TRYON_CUDA_CHECK(cudaGetLastError());
    if (chunks > 1) for_each(static_cast<std::size_t>(segments), cuda_detail::FoldChunks<T, Op>{partial, chunks, init, op, out});
  }

  template <class T>
  T read(const T* src) {
    T value;
    TRYON_CUDA_CHECK(cudaMemcpyAsync(&value, src, sizeof(T), cudaMemcpyDeviceToHost, lane_.stream));
    TRYON_CUDA_CHECK(cudaStreamSynchronize(lane_.stream));
    return value;
  }
  template <class T>
  void write(T* dst, const T& value) {
    TRYON_CUDA_CHECK(cudaMemcpyAsync(dst, &value, sizeof(T), cudaMemcpyHostToDevice, lane_.stream));
    TRYON_CUDA_CHECK(cudaStreamSynchronize(lane_.stream));
  }

  void synchronize() { TRYON_CUDA_CHECK(cudaStreamSynchronize(lane_.stream)); }

  // Enqueues side() on a second stream and main() on this one, so that
  // their kernels may run at the same time (a small garment's stages each
  // fill a fraction of the device); what is enqueued afterwards waits for
  // both. The two must not touch the same data. Each stream has its own
  // scratch, so either may sort, scan or reduce. Works inside a graph
  // capture too: the side stream's work becomes a parallel branch.
  template <class Side, class Main>
  void fork_join(Side&& side, Main&& main) {
    if (!side_.stream) {
      TRYON_CUDA_CHECK(cudaStreamCreate(&side_.stream));
      TRYON_CUDA_CHECK(cudaEventCreateWithFlags(&fork_event_, cudaEventDisableTiming));
      TRYON_CUDA_CHECK(cudaEventCreateWithFlags(&join_event_, cudaEventDisableTiming));
    }
    TRYON_CUDA_CHECK(cudaEventRecord(fork_event_, lane_.stream));
    TRYON_CUDA_CHECK(cudaStreamWaitEvent(side_.stream, fork_event_, 0));
    {
      // Every enqueue inside side() goes to the side stream, with its scratch.
      struct OnSide {
        CudaBackend& b;
        explicit OnSide(CudaBackend& backend) : b(backend) { std::swap(b.lane_, b.side_); }
        ~OnSide() { std::swap(b.lane_, b.side_); }
      } on_side(*this);
      side();
    }
    main();
    TRYON_CUDA_CHECK(cudaEventRecord(join_event_, side_.stream));
    TRYON_CUDA_CHECK(cudaStreamWaitEvent(lane_.stream, join_event_, 0));
  }

  // A fixed sequence of launches, captured once into a CUDA graph and then
  // replayed: one launch instead of hundreds. The launches must read and
  // write the same buffers with the same arguments every time.
  class Graph {
   public:
    Graph() = default;
    Graph(const Graph&) = delete;
    Graph& operator=(const Graph&) = delete;
    ~Graph() {
      if (exec_) cudaGraphExecDestroy(exec_);
    }

   private:
    friend class CudaBackend;
    cudaGraphExec_t exec_ = nullptr;
    bool ran_ = false;
    std::uint64_t scratch_generation_ = 0;  // the backend's when captured
  };
  // The first call runs the work directly, which sizes any scratch buffer it
  // needs (no allocation may happen during a capture); the second captures
  // it; later calls replay the graph. A graph captured before some other
  // work moved the scratch (grow_scratch) is captured again: it holds the
  // freed addresses. Scratch only grows, so that capture allocates nothing.
  // TRYON_CUDA_GRAPHS=0 in the environment runs the work directly every
  // time (for sanitizers and profilers that want the plain launches).
  template <class Enqueue>
  void replay(Graph& g, Enqueue&& enqueue) {
    if (!g.ran_ || !graphs_enabled()) {
      g.ran_ = true;
      enqueue();
      return;
    }
    if (g.exec_ && g.scratch_generation_ != scratch_generation_) {
      // A launch still in flight completes; the driver frees it after.
      TRYON_CUDA_CHECK(cudaGraphExecDestroy(g.exec_));
      g.exec_ = nullptr;
    }
    if (!g.exec_) {
      cudaGraph_t graph = nullptr;
      TRYON_CUDA_CHECK(cudaStreamBeginCapture(lane_.stream, cudaStreamCaptureModeThreadLocal));
      try {
        enqueue();
      } catch (...) {
        cudaStreamEndCapture(lane_.stream, &graph);
        if (graph) cudaGraphDestroy(graph);
        throw;
      }
      TRYON_CUDA_CHECK(cudaStreamEndCapture(lane_.stream, &graph));
      const cudaError_t status = cudaGraphInstantiate(&g.exec_, graph, 0);
      cudaGraphDestroy(graph);
      TRYON_CUDA_CHECK(status);
      g.scratch_generation_ = scratch_generation_;
    }
    TRYON_CUDA_CHECK(cudaGraphLaunch(g.exec_, lane_.stream));
  }

  static bool graphs_enabled() {
    static const bool enabled = [] {
      const char* v = std::getenv("TRYON_CUDA_GRAPHS");
      return !(v && std::string(v) == "0");
    }();
    return enabled;
  }

  // Stage timing with CUDA events, created on first use. An event recorded
  // while the stream is captured becomes a node of the graph (an external
  // event), so the graph's replays record it again.
  class Event {
   public:
    Event() = default;
    Event(const Event&) = delete;
    Event& operator=(const Event&) = delete;
    ~Event() {
      if (event_) cudaEventDestroy(event_);
    }

   private:
    friend class CudaBackend;
    cudaEvent_t event_ = nullptr;
  };
  void record(Event& e) {
    if (!e.event_) TRYON_CUDA_CHECK(cudaEventCreate(&e.event_));
    cudaStreamCaptureStatus capture = cudaStreamCaptureStatusNone;
    TRYON_CUDA_CHECK(cudaStreamIsCapturing(lane_.stream, &capture));
    if (capture == cudaStreamCaptureStatusActive)
      TRYON_CUDA_CHECK(cudaEventRecordWithFlags(e.event_, lane_.stream, cudaEventRecordExternal));
    else
      TRYON_CUDA_CHECK(cudaEventRecord(e.event_, lane_.stream));
  }
  double elapsed_ms(const Event& a, const Event& b) {
    if (!a.event_ || !b.event_) throw Error("tryon: elapsed_ms of an event never recorded");
    TRYON_CUDA_CHECK(cudaEventSynchronize(b.event_));
    float ms = 0.f;
    TRYON_CUDA_CHECK(cudaEventElapsedTime(&ms, a.event_, b.event_));
    return ms;
  }

 private:
  template <int G, class F>
  void for_each_lanes_of(std::size_t n, const F& f) {
    if (n == 0) return;
    if (n > static_cast<std::size_t>(INT_MAX / G))
      throw BackendError("tryon: " + std::to_string(n) + " elements of " + std::to_string(G) +
                         " threads each are more than one launch holds");
    const std::size_t threads = n * G;
    const int block = threads_for(threads);  // a multiple of 32, so of G
    const int grid = static_cast<int>((threads + block - 1) / block);
    cuda_detail::for_each_lanes_kernel<G><<<grid, block, 0, lane_.stream>>>(static_cast<int>(n), f);
    TRYON_CUDA_CHECK(cudaGetLastError());
  }

  // A stream with its scratch (sort_pairs, exclusive_scan, reduce).
  struct Lane {
    cudaStream_t stream = nullptr;
    Buffer<std::uint32_t> keys, values;
    Buffer<std::uint64_t> keys64;
    Buffer<unsigned char> temp;
    Buffer<std::uint32_t>& keys_of(std::uint32_t*) { return keys; }
    Buffer<std::uint64_t>& keys_of(std::uint64_t*) { return keys64; }
  };
  // Grows a lane's scratch to n; a move to a new allocation starts a new
  // generation of scratch addresses (see replay).
  template <class T>
  void grow_scratch(Buffer<T>& scratch, std::size_t n) {
    const T* before = scratch.data();
    scratch.resize(n);
    if (before && scratch.data() != before) ++scratch_generation_;
  }
  std::uint64_t scratch_generation_ = 0;
  Lane lane_;  // where work is enqueued: the main stream, or the side stream within fork_join
  Lane side_;  // the other one (created by the first fork_join)
  cudaEvent_t fork_event_ = nullptr, join_event_ = nullptr;
  std::size_t fused_shared_limit_ = 0;
  int multiprocessors_ = 1;
  void* staging_ = nullptr;  // pinned, for upload_async
  std::size_t staging_bytes_ = 0;
  cudaEvent_t staging_event_ = nullptr;
};

}  // namespace tryon
