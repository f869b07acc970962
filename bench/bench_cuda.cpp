// GPU benchmarks through tryon::cuda (built with the host compiler). Device
// times come from CUDA events after a warm-up; a frame is timed from the host
// after synchronizing, so it includes the launch overhead.
#include <benchmark/benchmark.h>

#include <chrono>

#include "bench_common.hpp"
#include "tryon/cuda.hpp"

using namespace tryon;
using namespace bvh_cases;

static void BM_CudaLbvhBuild(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(0)), Layout::random, 1);
  cuda::Lbvh tree;
  tree.build(s.boxes());
  for (auto _ : state) state.SetIterationTime(tree.time_build_ms(1) / 1e3);
}
BENCHMARK(BM_CudaLbvhBuild)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->UseManualTime()->Unit(benchmark::kMicrosecond);

static void BM_CudaLbvhRefit(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(0)), Layout::random, 1);
  cuda::Lbvh tree;
  tree.build(s.boxes());
  for (auto _ : state) state.SetIterationTime(tree.time_refit_ms(1) / 1e3);
}
BENCHMARK(BM_CudaLbvhRefit)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->UseManualTime()->Unit(benchmark::kMicrosecond);

static void BM_CudaNearest(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(1)), Layout::random, 2);
  const std::vector<Vec3> pts = random_points(static_cast<int>(state.range(0)), 3);
  cuda::Lbvh tree;
  tree.build(s.boxes());
  for (auto _ : state) state.SetIterationTime(tree.time_nearest_ms(s.verts, s.tris, pts, 0.05f, 1) / 1e3);
}
BENCHMARK(BM_CudaNearest)->Args({7000, 10000})->Args({7000, 100000})->Args({100000, 10000})->Args({100000, 100000})
    ->UseManualTime()->Unit(benchmark::kMicrosecond);

static void BM_CudaFrame(benchmark::State& state) {
  const bench::Scene scene = bench::make_scene(10000, static_cast<int>(state.range(0)));
  cuda::Simulator<Verlet, Lbvh> sim(scene.garment, scene.body, SimParams{});
  int f = 0;
  std::vector<MatrixX3f> poses;
  for (int k = 0; k < 64; ++k) poses.push_back(bench::body_pose(scene, k));
  sim.step(poses[0]);
  sim.synchronize();
  double dbvh = 0, fp = 0, sbvh = 0, it = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step(poses[++f % 64]);
    sim.synchronize();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    const FrameStats& s = sim.stats();
    dbvh += s.dbvh_ms;
    fp += s.feature_points_ms;
    sbvh += s.sbvh_ms;
    it += s.iterations_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["vertices"] = sim.num_vertices();
  state.counters["dbvh_ms"] = dbvh / n;
  state.counters["features_ms"] = fp / n;
  state.counters["sbvh_ms"] = sbvh / n;
  state.counters["iter_ms"] = it / n;
}
BENCHMARK(BM_CudaFrame)->Arg(7000)->Arg(100000)->UseManualTime()->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  std::string why;
  if (!cuda::available(&why)) {
    std::fprintf(stderr, "bench_cuda: no CUDA device: %s\n", why.c_str());
    return 1;
  }
  benchmark::AddCustomContext("device", cuda::device_name());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
