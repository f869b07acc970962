// The CesiumMan batch's frame split by stage (a diagnostic, with
// stage-clocks.patch): a build of the library with TRYON_CUDA_STAGE_CLOCKS
// clocks each barrier of the fused batch kernel (tryon::cuda::take_stage_clocks).
// Steps `pairs` walks (default 264: one wave at 2 blocks a multiprocessor
// on 132 multiprocessors), Gauss-Seidel or Jacobi, past the warm-up, then
// FRAMES frames one at a time, and prints for each frame launched as one
// kernel (no tree rebuilt) the mean cycles a block of each barrier's stage,
// in the order frame.hpp runs them.
//   stage_clocks [pairs] [jacobi 0/1] [frames]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench_rumba.hpp"
#include "tryon/cuda.hpp"

using namespace tryon;

int main(int argc, char** argv) {
  const int pairs = argc > 1 ? std::atoi(argv[1]) : 264;
  const bool jacobi = argc > 2 && std::atoi(argv[2]) != 0;
  const int frames = argc > 3 ? std::atoi(argv[3]) : 4;
  const bench::RumbaCase c = bench::cesium_skirt(56, 128, 48);
  SimParams p = c.params;
  p.solver = jacobi ? Solver::jacobi : Solver::gauss_seidel;
  cuda::BatchSimulator<Verlet> batch(std::vector<Garment>(pairs, c.garment), std::vector<Body>(pairs, c.body), p);
  batch.set_blocks_per_sm(2);
  std::vector<std::vector<JointTransform>> joints(pairs);
  auto step = [&](std::size_t k) {
    for (int q = 0; q < pairs; ++q) joints[q] = c.joints[(k + 5 * q) % c.joints.size()];
    batch.step_skinned(joints);
  };
  const int warm_up = 2 * std::max(p.dbvh_rebuild_interval, p.sbvh_rebuild_interval) + 2;
  std::size_t k = 0;
  for (; k < static_cast<std::size_t>(warm_up); ++k) step(k);
  unsigned long long launches = 0;
  cuda::take_stage_clocks(&launches);
  std::printf("%d pairs, %s, fused %d\n", pairs, jacobi ? "Jacobi" : "Gauss-Seidel", batch.fused() ? 1 : 0);
  for (int f = 0; f < frames; ++f, ++k) {
    step(k);
    const std::vector<cuda::StageClock> clocks = cuda::take_stage_clocks(&launches);
    if (launches != 1) {
      std::printf("frame %zu: %llu launches (a rebuild frame), left out\n", k, launches);
      continue;
    }
    double total = 0;
    std::printf("frame %zu: %zu barriers\n", k, clocks.size());
    for (std::size_t s = 0; s < clocks.size(); ++s) {
      const double mean = static_cast<double>(clocks[s].cycles) / static_cast<double>(clocks[s].blocks);
      total += mean;
      std::printf("  stage %3zu  blocks %6llu  mean cycles a block %10.0f\n", s, clocks[s].blocks, mean);
    }
    std::printf("  all stages: %.0f cycles a block\n", total);
  }
  return 0;
}
