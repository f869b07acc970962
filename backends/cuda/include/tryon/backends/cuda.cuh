// The CUDA backend. Included only by the library's own .cu files: users reach
// the GPU through tryon/cuda.hpp, whose interface holds no CUDA headers.
#pragma once

#include <cuda_runtime.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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
template <class T>
struct FillOp {
  T* dst;
  T value;
  __device__ void operator()(int i) const { dst[i] = value; }
};
}  // namespace cuda_detail

class CudaBackend {
 public:
  static constexpr const char* name = "cuda";
  static constexpr bool is_device = true;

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
    int count = 0;
    const cudaError_t status = cudaGetDeviceCount(&count);
    if (status != cudaSuccess || count == 0) {
      cudaGetLastError();  // clear the sticky error of a failed probe
      throw BackendError(std::string("tryon: no usable CUDA device: ") +
                         (status == cudaSuccess ? "no device found" : cudaGetErrorString(status)));
    }
    // A blocking stream: synchronous copies on the legacy stream order after its work.
    TRYON_CUDA_CHECK(cudaStreamCreate(&stream_));
  }
  CudaBackend(const CudaBackend&) = delete;
  CudaBackend& operator=(const CudaBackend&) = delete;
  ~CudaBackend() {
    for (cudaEvent_t e : events_)
      if (e) cudaEventDestroy(e);
    if (stream_) cudaStreamDestroy(stream_);
  }

  cudaStream_t stream() const { return stream_; }

  template <class F>
  void for_each(std::size_t n, const F& f) {
    if (n == 0) return;
    const int block = 256;
    const int grid = static_cast<int>((n + block - 1) / block);
    cuda_detail::for_each_kernel<<<grid, block, 0, stream_>>>(static_cast<int>(n), f);
    TRYON_CUDA_CHECK(cudaGetLastError());
  }

  // Runs f(i) for the groups [offsets[g], offsets[g+1]) one after the other,
  // each group in parallel: a launch per group.
  template <class F>
  void for_each_group(const std::vector<int>& offsets, const F& f) {
    for (std::size_t g = 0; g + 1 < offsets.size(); ++g) {
      const int n = offsets[g + 1] - offsets[g];
      if (n == 0) continue;
      const int block = 256;
      cuda_detail::for_each_offset_kernel<<<(n + block - 1) / block, block, 0, stream_>>>(offsets[g], n, f);
      TRYON_CUDA_CHECK(cudaGetLastError());
    }
  }

  template <class T>
  void fill(T* dst, std::size_t n, T value) {
    for_each(n, cuda_detail::FillOp<T>{dst, value});
  }

  template <class T>
  void copy(T* dst, const T* src, std::size_t n) {
    if (n) TRYON_CUDA_CHECK(cudaMemcpyAsync(dst, src, n * sizeof(T), cudaMemcpyDeviceToDevice, stream_));
  }

  // Stable radix sort of (key, value) pairs on bits [0, key_bits), in place.
  void sort_pairs(std::uint32_t* keys, std::uint32_t* values, std::size_t n, int key_bits = 32) {
    if (n < 2) return;
    scratch_keys_.resize(n);
    scratch_values_.resize(n);
    cub::DoubleBuffer<std::uint32_t> k(keys, scratch_keys_.data()), v(values, scratch_values_.data());
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, static_cast<int>(n), 0, key_bits, stream_));
    temp_.resize(bytes);
    TRYON_CUDA_CHECK(
        cub::DeviceRadixSort::SortPairs(temp_.data(), bytes, k, v, static_cast<int>(n), 0, key_bits, stream_));
    if (k.Current() != keys) {
      copy(keys, k.Current(), n);
      copy(values, v.Current(), n);
    }
  }

  template <class T>
  void exclusive_scan(const T* in, T* out, std::size_t n) {
    if (n == 0) return;
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, bytes, in, out, static_cast<int>(n), stream_));
    temp_.resize(bytes);
    TRYON_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(temp_.data(), bytes, in, out, static_cast<int>(n), stream_));
  }

  // *out = op over init and in[0..n); out is device memory, so nothing synchronizes.
  template <class T, class Op>
  void reduce(const T* in, std::size_t n, T init, Op op, T* out) {
    std::size_t bytes = 0;
    TRYON_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, in, out, static_cast<int>(n), op, init, stream_));
    temp_.resize(bytes);
    TRYON_CUDA_CHECK(cub::DeviceReduce::Reduce(temp_.data(), bytes, in, out, static_cast<int>(n), op, init, stream_));
  }

  template <class T>
  T read(const T* src) {
    T value;
    TRYON_CUDA_CHECK(cudaMemcpyAsync(&value, src, sizeof(T), cudaMemcpyDeviceToHost, stream_));
    TRYON_CUDA_CHECK(cudaStreamSynchronize(stream_));
    return value;
  }
  template <class T>
  void write(T* dst, const T& value) {
    TRYON_CUDA_CHECK(cudaMemcpyAsync(dst, &value, sizeof(T), cudaMemcpyHostToDevice, stream_));
    TRYON_CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  void synchronize() { TRYON_CUDA_CHECK(cudaStreamSynchronize(stream_)); }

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
  };
  template <class Enqueue>
  void replay(Graph& g, Enqueue&& enqueue) {
    if (!g.exec_) {
      cudaGraph_t graph = nullptr;
      TRYON_CUDA_CHECK(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal));
      try {
        enqueue();
      } catch (...) {
        cudaStreamEndCapture(stream_, &graph);
        if (graph) cudaGraphDestroy(graph);
        throw;
      }
      TRYON_CUDA_CHECK(cudaStreamEndCapture(stream_, &graph));
      const cudaError_t status = cudaGraphInstantiate(&g.exec_, graph, 0);
      cudaGraphDestroy(graph);
      TRYON_CUDA_CHECK(status);
    }
    TRYON_CUDA_CHECK(cudaGraphLaunch(g.exec_, stream_));
  }

  // Stage timing with CUDA events from a fixed ring (no allocation per frame).
  // A recorded event stays valid until kEvents more have been recorded.
  using Event = int;
  static constexpr int kEvents = 32;
  Event record() {
    if (!events_[0])
      for (cudaEvent_t& e : events_) TRYON_CUDA_CHECK(cudaEventCreate(&e));
    const int id = next_event_;
    next_event_ = (next_event_ + 1) % kEvents;
    TRYON_CUDA_CHECK(cudaEventRecord(events_[id], stream_));
    return id;
  }
  double elapsed_ms(Event a, Event b) {
    TRYON_CUDA_CHECK(cudaEventSynchronize(events_[b]));
    float ms = 0.f;
    TRYON_CUDA_CHECK(cudaEventElapsedTime(&ms, events_[a], events_[b]));
    return ms;
  }

 private:
  cudaStream_t stream_ = nullptr;
  cudaEvent_t events_[kEvents] = {};
  int next_event_ = 0;
  Buffer<std::uint32_t> scratch_keys_, scratch_values_;
  Buffer<unsigned char> temp_;
};

}  // namespace tryon
