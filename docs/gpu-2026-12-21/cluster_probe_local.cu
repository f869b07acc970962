// A second probe of the cluster path's racecheck failure (runs 17 to 19).
// cluster_probe.cu passed under racecheck; the library's cluster kernel,
// which fails there, differs from it in using local memory (spills, 112 to
// 116 bytes) and a call stack. This kernel is that probe's launch (one
// cluster of N blocks of 512 threads, cudaLaunchKernelEx, global memory
// across the cluster's barrier) with a local array indexed at run time and
// a recursive call, so that both live in local memory; with "heavy", no
// call but 160 values live across the barriers, so that the kernel takes
// all 128 registers a thread and spills the rest, as the library's does;
// with "count", each step also sums a value over the cluster with a warp
// shuffle and one atomic a warp, as the library's ClusterExec::count does;
// with "generic", each step passes a local array to a function that reads
// it through a generic pointer.
//   nvcc -O2 -arch=sm_90 -o cluster_probe_local cluster_probe_local.cu
//   ./cluster_probe_local N [heavy|count|generic]   (N: 1 to 16; exit 0 when every value is right)
#include <cooperative_groups.h>
#include <cuda_runtime.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace cg = cooperative_groups;

constexpr int kThreads = 512;
constexpr int kSteps = 20;
constexpr int kDepth = 4;

#define CHECK(call)                                                                             \
  do {                                                                                          \
    const cudaError_t e = (call);                                                               \
    if (e != cudaSuccess) {                                                                     \
      std::fprintf(stderr, "%s: %s (%s)\n", #call, cudaGetErrorName(e), cudaGetErrorString(e)); \
      std::exit(2);                                                                             \
    }                                                                                           \
  } while (0)

// Recursive, so its frames are on the stack; the array is indexed by a
// value known only at run time, so it is in local memory.
__host__ __device__ __noinline__ int scrambled(int seed, int depth) {
  int local[32];
  for (int i = 0; i < 32; ++i) local[i] = seed * (i + 1) + depth;
  int r = local[(seed + depth) & 31];
  if (depth > 0) r += scrambled(r & 0xff, depth - 1);
  return r;
}

// Called with a pointer to the caller's local array: the callee reads it
// through a generic address (the ABI passes pointers as generic), as the
// library's stages read their functor, a struct in local memory, by
// reference.
__host__ __device__ __noinline__ int sum_through(const int* p, int n) {
  int s = 0;
  for (int i = 0; i < n; ++i) s += p[i] * (i + 1);
  return s;
}

// Every register a thread may have at 512 threads a block (128), and
// spills beyond them: kLive values stay live across the cluster's barriers.
constexpr int kLive = 160;

template <bool kHeavy, bool kCount, bool kGeneric = false>
__global__ void __launch_bounds__(kThreads) probe_kernel(int* a, int* b, int* sums) {
  const cg::cluster_group cluster = cg::this_cluster();
  const int threads = static_cast<int>(cluster.num_blocks() * blockDim.x);
  const int rank = static_cast<int>(cluster.block_rank() * blockDim.x + threadIdx.x);
  int live[kLive];
  if (kHeavy) {
#pragma unroll
    for (int i = 0; i < kLive; ++i) live[i] = b[(rank + i) % threads] + i;  // b starts at 0: live[i] == i
  }
  for (int step = 0; step < kSteps; ++step) {
    // Heavy: no call, whose frame would take the live values off registers.
    int value = kHeavy ? (rank + step) * 2654435761u >> 7 : scrambled(rank + step, kDepth);
    if (kGeneric) {
      int local[32];
      for (int i = 0; i < 32; ++i) local[i] = value ^ (i * 7919);
      const int* p = local;
      asm volatile("mov.b64 %0, %0;" : "+l"(p));  // hides that p is local: generic loads
      value = sum_through(p, 32);
    }
    if (kHeavy) {
#pragma unroll
      for (int i = 0; i < kLive; ++i) {
        value ^= live[i] * (step + 1);
        live[i] += value & 1;
      }
    }
    a[rank] = value;
    cluster.sync();  // a is written everywhere before anyone reads it
    b[rank] += a[(rank + blockDim.x) % threads];  // another block's value
    if (kCount) {  // as the library's ClusterExec::count: a warp's sum, one atomic a warp
      int mine = a[rank] & 0xff;
      for (int offset = 16; offset > 0; offset /= 2) mine += __shfl_down_sync(0xffffffffu, mine, offset);
      if (threadIdx.x % 32 == 0) atomicAdd(&sums[step], mine);
    }
    cluster.sync();  // read everywhere before the next step writes
  }
}

// What probe_kernel writes to a for thread `rank` at `step`.
int expected_value(int rank, int step, bool heavy, std::vector<int>& live, bool generic = false) {
  int value = heavy ? (rank + step) * 2654435761u >> 7 : scrambled(rank + step, kDepth);
  if (generic) {
    int local[32];
    for (int i = 0; i < 32; ++i) local[i] = value ^ (i * 7919);
    value = sum_through(local, 32);
  }
  if (heavy)
    for (int i = 0; i < kLive; ++i) {
      value ^= live[i] * (step + 1);
      live[i] += value & 1;
    }
  return value;
}

int main(int argc, char** argv) {
  const int blocks = argc > 1 ? std::atoi(argv[1]) : 16;
  const std::string mode = argc > 2 ? argv[2] : "";
  const bool heavy = mode == "heavy", count = mode == "count", generic = mode == "generic";
  if (blocks < 1 || blocks > 16 || (argc > 2 && !heavy && !count && !generic)) {
    std::fprintf(stderr, "usage: cluster_probe_local N [heavy|count|generic]   (N: 1 to 16)\n");
    return 2;
  }
  // The recursion's depth is not known to the compiler: give it room.
  CHECK(cudaDeviceSetLimit(cudaLimitStackSize, 8192));
  const auto kernel = heavy     ? probe_kernel<true, false>
                      : count   ? probe_kernel<false, true>
                      : generic ? probe_kernel<false, false, true>
                                : probe_kernel<false, false>;
  const int n = blocks * kThreads;
  int *a = nullptr, *b = nullptr, *sums = nullptr;
  CHECK(cudaMalloc(&a, n * sizeof(int)));
  CHECK(cudaMalloc(&b, n * sizeof(int)));
  CHECK(cudaMalloc(&sums, kSteps * sizeof(int)));
  CHECK(cudaMemset(b, 0, n * sizeof(int)));
  CHECK(cudaMemset(sums, 0, kSteps * sizeof(int)));
  if (blocks > 8) CHECK(cudaFuncSetAttribute(kernel, cudaFuncAttributeNonPortableClusterSizeAllowed, 1));
  cudaFuncAttributes attributes = {};
  CHECK(cudaFuncGetAttributes(&attributes, kernel));
  cudaLaunchAttribute attribute[1];
  attribute[0].id = cudaLaunchAttributeClusterDimension;
  attribute[0].val.clusterDim.x = static_cast<unsigned>(blocks);
  attribute[0].val.clusterDim.y = 1;
  attribute[0].val.clusterDim.z = 1;
  cudaLaunchConfig_t config = {};
  config.gridDim = dim3(static_cast<unsigned>(blocks));
  config.blockDim = dim3(kThreads);
  config.attrs = attribute;
  config.numAttrs = 1;
  int potential = 0;
  CHECK(cudaOccupancyMaxPotentialClusterSize(&potential, kernel, &config));
  std::printf("cluster of %d blocks (the device's largest for this kernel: %d); %d registers, %zu bytes local a thread\n",
              blocks, potential, attributes.numRegs, attributes.localSizeBytes);
  CHECK(cudaLaunchKernelEx(&config, kernel, a, b, sums));
  CHECK(cudaGetLastError());
  CHECK(cudaDeviceSynchronize());
  std::vector<int> host(n);
  CHECK(cudaMemcpy(host.data(), b, n * sizeof(int), cudaMemcpyDeviceToHost));
  int wrong = 0;
  for (int i = 0; i < n; ++i) {
    const int other = (i + kThreads) % n;
    std::vector<int> live(kLive);
    for (int k = 0; k < kLive; ++k) live[k] = k;
    int expected = 0;
    for (int step = 0; step < kSteps; ++step) expected += expected_value(other, step, heavy, live, generic);
    if (host[i] != expected) ++wrong;
  }
  if (count) {  // each step's sum of (value & 0xff) over the cluster
    std::vector<int> got(kSteps);
    CHECK(cudaMemcpy(got.data(), sums, kSteps * sizeof(int), cudaMemcpyDeviceToHost));
    std::vector<int> unused;
    for (int step = 0; step < kSteps; ++step) {
      int expected = 0;
      for (int i = 0; i < n; ++i) expected += expected_value(i, step, false, unused) & 0xff;
      if (got[step] != expected) ++wrong;
    }
  }
  std::printf("%d of %d values wrong\n", wrong, n + (count ? kSteps : 0));
  CHECK(cudaFree(a));
  CHECK(cudaFree(b));
  CHECK(cudaFree(sums));
  return wrong == 0 ? 0 : 1;
}
