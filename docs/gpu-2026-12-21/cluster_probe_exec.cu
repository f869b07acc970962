// A probe of the cluster path's racecheck failure that grows the library-
// free probes (cluster_probe_local.cu, which pass) towards the library's
// kernel: the library's own ClusterExec (its rank, its barrier, its count)
// runs one of the library's per-element functions (Fill), which the kernel
// reads from device memory through a pointer, as the cluster kernel reads
// its program. Run 26 found any one stage with its barrier enough for the
// library's kernel to fail under racecheck.
//   nvcc -O2 -std=c++17 -arch=sm_90 --expt-relaxed-constexpr -I include \
//        -I backends/cuda/include -o cluster_probe_exec cluster_probe_exec.cu
//   ./cluster_probe_exec N   (N: 1 to 16; exit 0 when every value is right)
#include <cstdio>
#include <vector>

#include "tryon/backends/cuda.cuh"

constexpr int kThreads = tryon::cuda_detail::kFusedThreads;
constexpr int kSteps = 20;

#define CHECK(call)                                                                             \
  do {                                                                                          \
    const cudaError_t e = (call);                                                               \
    if (e != cudaSuccess) {                                                                     \
      std::fprintf(stderr, "%s: %s (%s)\n", #call, cudaGetErrorName(e), cudaGetErrorString(e)); \
      std::exit(2);                                                                             \
    }                                                                                           \
  } while (0)

__global__ void __launch_bounds__(kThreads) probe_kernel(const tryon::Fill<int>* fills, int n, int* counter) {
  const cooperative_groups::cluster_group cluster = cooperative_groups::this_cluster();
  tryon::cuda_detail::ClusterExec ex{static_cast<int>(cluster.block_rank() * blockDim.x + threadIdx.x),
                                     static_cast<int>(cluster.num_blocks() * blockDim.x)};
  for (int step = 0; step < kSteps; ++step) {
    ex.for_each(n, fills[step % 2]);                   // one stage and its barrier
    ex.count(n, fills[step % 2].dst, &counter[step]);  // the values >= 0
  }
}

int main(int argc, char** argv) {
  const int blocks = argc > 1 ? std::atoi(argv[1]) : 16;
  if (blocks < 1 || blocks > 16) {
    std::fprintf(stderr, "usage: cluster_probe_exec N   (N: 1 to 16)\n");
    return 2;
  }
  const int n = 7168;
  int *values = nullptr, *counter = nullptr;
  tryon::Fill<int>* fills = nullptr;
  CHECK(cudaMalloc(&values, n * sizeof(int)));
  CHECK(cudaMalloc(&counter, kSteps * sizeof(int)));
  CHECK(cudaMalloc(&fills, 2 * sizeof(tryon::Fill<int>)));
  const tryon::Fill<int> host_fills[2] = {{values, 1}, {values, -1}};  // even steps count n, odd 0
  CHECK(cudaMemcpy(fills, host_fills, sizeof host_fills, cudaMemcpyHostToDevice));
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
  std::printf("cluster of %d blocks\n", blocks);
  CHECK(cudaLaunchKernelEx(&config, probe_kernel, static_cast<const tryon::Fill<int>*>(fills), n, counter));
  CHECK(cudaGetLastError());
  CHECK(cudaDeviceSynchronize());
  std::vector<int> got(kSteps);
  CHECK(cudaMemcpy(got.data(), counter, kSteps * sizeof(int), cudaMemcpyDeviceToHost));
  int wrong = 0;
  for (int step = 0; step < kSteps; ++step) wrong += got[step] != (step % 2 == 0 ? n : 0);
  std::printf("%d of %d values wrong\n", wrong, kSteps);
  CHECK(cudaFree(values));
  CHECK(cudaFree(counter));
  CHECK(cudaFree(fills));
  return wrong == 0 ? 0 : 1;
}
