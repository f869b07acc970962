// A full simulator frame and its stages on the CPU backend: a tube garment on
// a capsule body of about 10K triangles, 25 iterations. range(0): garment
// vertices; range(1): BVH rebuild interval in frames (1: rebuild every frame,
// 10: the default, refit in between).
#include <benchmark/benchmark.h>

#include <chrono>

#include "bench_common.hpp"
#include "bench_rumba.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/batch.hpp"

using namespace tryon;

static void BM_CpuFrame(benchmark::State& state) {
  const bench::Scene scene = bench::make_scene(10000, static_cast<int>(state.range(0)));
  SimParams params;
  params.dbvh_rebuild_interval = params.sbvh_rebuild_interval = static_cast<int>(state.range(1));
  Simulator<CpuBackend, Verlet, Lbvh> sim(scene.garment, scene.body, params);
  int f = 0;
  bench::StageTimes times;
  for (auto _ : state) {
    sim.step(bench::body_pose(scene, ++f));
    times.add(sim.stats());
  }
  times.report(state, sim.num_vertices());
}
BENCHMARK(BM_CpuFrame)->Args({7000, 10})->Args({7000, 1})->Args({100000, 10})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The CPU reference on the mannequin: the 7K skirt (range 0 = 0) or the
// shipped dress (1), frames of the Rumba dance; range 1: the solver
// (0 Gauss-Seidel, 1 Jacobi).
static void BM_CpuRumbaFrame(benchmark::State& state) {
  const bench::RumbaCase c = state.range(0) ? bench::rumba_dress(30) : bench::rumba_skirt(56, 128, 30);
  SimParams p = c.params;
  p.solver = state.range(1) ? Solver::jacobi : Solver::gauss_seidel;
  Simulator<CpuBackend, Verlet, Lbvh> sim(c.garment, c.body, p);
  std::size_t f = 0;
  for (auto _ : state) sim.step(c.poses[++f % c.poses.size()]);
  state.counters["vertices"] = sim.num_vertices();
}
BENCHMARK(BM_CpuRumbaFrame)->ArgNames({"garment", "jacobi"})->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// Making a BatchSimulator of range(0) CesiumMan walks with the 7K skirt on
// the CPU backend. range(1) = 0: every pair is given the same garment, which
// is checked and built once; 1: each pair's start shape is moved by its own
// few micrometres over the same rest shape, so that every pair builds its
// garment's topology and tables (which then equal the first pair's, and
// are shared): the ratio of the rows is what the reuse of equal inputs saves.
static void BM_CpuBatchBuild(benchmark::State& state) {
  static const bench::RumbaCase c = bench::cesium_skirt(56, 128, 2);
  const int pairs = static_cast<int>(state.range(0));
  std::vector<Garment> garments(static_cast<std::size_t>(pairs), c.garment);
  if (state.range(1))
    for (int k = 0; k < pairs; ++k) {
      Garment& g = garments[static_cast<std::size_t>(k)];
      g.rest_positions = c.garment.positions;
      g.positions.col(1).array() += 1e-6f * static_cast<float>(k);
    }
  const std::vector<Body> bodies(static_cast<std::size_t>(pairs), c.body);
  int tables = 0;
  double ms = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    BatchSimulator<CpuBackend, Verlet> batch(garments, bodies, c.params);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    tables = batch.garment_tables();
  }
  state.counters["garment_tables"] = tables;
  state.counters["ms_per_pair"] = ms / (static_cast<double>(state.iterations()) * pairs);  // the constructor alone
}
BENCHMARK(BM_CpuBatchBuild)->ArgNames({"pairs", "distinct"})->Args({64, 0})->Args({64, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

BENCHMARK_MAIN();
