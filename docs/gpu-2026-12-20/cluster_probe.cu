// A probe of run 18's racecheck failure, apart from the library: one
// thread-block cluster of N blocks of 512 threads (as the fused single-
// garment path launches it: one cluster a grid, cudaLaunchKernelEx), no
// shared memory, each step writing global memory, crossing the cluster's
// barrier and reading what another block wrote. If racecheck fails on this
// too, the tool fails on cluster launches, not on the library's kernel.
//   nvcc -O2 -arch=sm_90 -o cluster_probe cluster_probe.cu
//   ./cluster_probe N      (N: 1 to 16; exit 0 when every value is right)
#include <cooperative_groups.h>
#include <cuda_runtime.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace cg = cooperative_groups;

constexpr int kThreads = 512;
constexpr int kSteps = 50;

#define CHECK(call)                                                                  \
  do {                                                                               \
    const cudaError_t e = (call);                                                    \
    if (e != cudaSuccess) {                                                          \
      std::fprintf(stderr, "%s: %s (%s)\n", #call, cudaGetErrorName(e), cudaGetErrorString(e)); \
      std::exit(2);                                                                  \
    }                                                                                \
  } while (0)

__global__ void __launch_bounds__(kThreads) probe_kernel(int* a, int* b) {
  const cg::cluster_group cluster = cg::this_cluster();
  const int threads = static_cast<int>(cluster.num_blocks() * blockDim.x);
  const int rank = static_cast<int>(cluster.block_rank() * blockDim.x + threadIdx.x);
  for (int step = 0; step < kSteps; ++step) {
    a[rank] = rank + step;
    cluster.sync();  // a is written everywhere before anyone reads it
    b[rank] += a[(rank + blockDim.x) % threads];  // another block's value
    cluster.sync();  // read everywhere before the next step writes
  }
}

int main(int argc, char** argv) {
  const int blocks = argc > 1 ? std::atoi(argv[1]) : 16;
  if (blocks < 1 || blocks > 16) {
    std::fprintf(stderr, "cluster_probe: N must be 1 to 16\n");
    return 2;
  }
  const int n = blocks * kThreads;
  int *a = nullptr, *b = nullptr;
  CHECK(cudaMalloc(&a, n * sizeof(int)));
  CHECK(cudaMalloc(&b, n * sizeof(int)));
  CHECK(cudaMemset(b, 0, n * sizeof(int)));
  if (blocks > 8) CHECK(cudaFuncSetAttribute(probe_kernel, cudaFuncAttributeNonPortableClusterSizeAllowed, 1));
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
  CHECK(cudaOccupancyMaxPotentialClusterSize(&potential, probe_kernel, &config));
  std::printf("cluster of %d blocks (the device's largest for this kernel: %d)\n", blocks, potential);
  CHECK(cudaLaunchKernelEx(&config, probe_kernel, a, b));
  CHECK(cudaGetLastError());
  CHECK(cudaDeviceSynchronize());
  std::vector<int> host(n);
  CHECK(cudaMemcpy(host.data(), b, n * sizeof(int), cudaMemcpyDeviceToHost));
  int wrong = 0;
  for (int i = 0; i < n; ++i) {
    const int other = (i + kThreads) % n;
    const int expected = kSteps * other + kSteps * (kSteps - 1) / 2;  // sum over steps of other + step
    if (host[i] != expected) ++wrong;
  }
  std::printf("%d of %d values wrong\n", wrong, n);
  CHECK(cudaFree(a));
  CHECK(cudaFree(b));
  return wrong == 0 ? 0 : 1;
}
