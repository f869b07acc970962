// GPU benchmarks through tryon::cuda (built with the host compiler). Device
// times come from CUDA events after a warm-up; a frame is timed from the host
// after synchronizing, so it includes the launch overhead.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <memory>

#include "bench_common.hpp"
#include "bench_rumba.hpp"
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

// range(0) points' nearest of range(1) triangles, range(2) threads a query.
static void BM_CudaNearest(benchmark::State& state) {
  const Soup s = make_soup(static_cast<int>(state.range(1)), Layout::random, 2);
  const std::vector<Vec3> pts = random_points(static_cast<int>(state.range(0)), 3);
  cuda::Lbvh tree;
  tree.build(s.boxes());
  const int default_lanes = cuda::query_lanes();
  cuda::set_query_lanes(static_cast<int>(state.range(2)));
  for (auto _ : state) state.SetIterationTime(tree.time_nearest_ms(s.verts, s.tris, pts, 0.05f, 1) / 1e3);
  cuda::set_query_lanes(default_lanes);
}
BENCHMARK(BM_CudaNearest)->ArgNames({"points", "triangles", "lanes"})
    ->ArgsProduct({{7000, 100000}, {10000, 100000}, {1, 8, 32}})
    ->UseManualTime()->Unit(benchmark::kMicrosecond)->Iterations(100);  // each uploads its inputs first

static void BM_CudaFrame(benchmark::State& state) {
  const bench::Scene scene = bench::make_scene(10000, static_cast<int>(state.range(0)));
  cuda::Simulator<Verlet, Lbvh> sim(scene.garment, scene.body, SimParams{});
  int f = 0;
  std::vector<MatrixX3f> poses;
  for (int k = 0; k < 64; ++k) poses.push_back(bench::body_pose(scene, k));
  sim.step(poses[0]);
  sim.synchronize();
  bench::StageTimes times;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step(poses[++f % 64]);
    sim.synchronize();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    times.add(sim.stats());
  }
  times.report(state, sim.num_vertices());
}
BENCHMARK(BM_CudaFrame)->Arg(7000)->Arg(100000)->UseManualTime()->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- the mannequin
// range(0): the garment (RumbaGarment); range(1): the frame path (0
// multi_kernel, 1 fused). A frame is timed from the host: step() and a
// synchronize, so it includes the pose's conversion and upload and the
// launch; `device_ms` is the frame's span between its first and last CUDA
// event (inside the frame's graph).
enum RumbaGarment { kSkirt7k, kDress, kSkirt100k, kSkirt1m, kSkirt1m5, kSkirt2m };
static const bench::RumbaCase& rumba(int garment) {
  static std::map<int, std::unique_ptr<bench::RumbaCase>> cases;
  std::unique_ptr<bench::RumbaCase>& c = cases[garment];
  if (!c) {
    const int frames = 60;
    switch (garment) {
      case kSkirt7k: c.reset(new bench::RumbaCase(bench::rumba_skirt(56, 128, frames))); break;
      case kDress: c.reset(new bench::RumbaCase(bench::rumba_dress(frames))); break;
      case kSkirt100k: c.reset(new bench::RumbaCase(bench::rumba_skirt(250, 400, frames))); break;
      case kSkirt1m: c.reset(new bench::RumbaCase(bench::rumba_skirt(1000, 1000, frames))); break;
      case kSkirt1m5: c.reset(new bench::RumbaCase(bench::rumba_skirt(1225, 1225, frames))); break;
      default: c.reset(new bench::RumbaCase(bench::rumba_skirt(1414, 1414, frames))); break;
    }
  }
  return *c;
}

// Simulators are built once and kept across repetitions (a batch of
// hundreds takes seconds to build on the host).
template <class T, class Make>
static T& cached(std::map<long, std::unique_ptr<T>>& cache, long key, Make make) {
  std::unique_ptr<T>& p = cache[key];
  if (!p) p.reset(make());
  return *p;
}

// make() timed on the host, in seconds, into *seconds.
template <class Make>
static auto timed(double* seconds, Make make) {
  const auto t0 = std::chrono::steady_clock::now();
  auto* made = make();
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return made;
}

// Frames enough that each kind of frame (which trees it rebuilds) has run
// twice, so that every graph is captured before the timing.
static int warm_up_frames(const SimParams& p) { return 2 * std::max(p.dbvh_rebuild_interval, p.sbvh_rebuild_interval) + 2; }

// A frame of garment `garment` on the Rumba mannequin; `threads` a block of
// the per-element launches (0: automatic; tryon::cuda::set_threads_per_block).
// `lanes`: threads a contact candidate's query (0: the default;
// tryon::cuda::set_query_lanes). `lead`: SimParams::refresh_lead; `lag`:
// SimParams::first_query_lag (-1: the solver's).
static void rumba_frame(benchmark::State& state, int garment, bool fused, bool jacobi, int threads,
                        bool face_collisions, int lanes = 0, int lead = -1, int lag = -1) {
  const bench::RumbaCase& c = rumba(garment);
  SimParams p = c.params;
  p.frame_path = fused ? FramePath::fused : FramePath::multi_kernel;
  p.solver = jacobi ? Solver::jacobi : Solver::gauss_seidel;
  p.face_collisions = face_collisions;
  p.refresh_lead = lead;
  p.first_query_lag = lag;
  static std::map<long, std::unique_ptr<cuda::Simulator<Verlet, Lbvh>>> sims;
  // The launches keep the block size of the first frames (their graphs).
  cuda::set_threads_per_block(threads);
  const int default_lanes = cuda::query_lanes();
  if (lanes > 0) cuda::set_query_lanes(lanes);
  auto& sim = cached(sims, 67108864L * (lag + 1) + 4194304L * (lead + 1) + 65536L * lanes + 4096 * garment + 2048 * face_collisions + 1024 * fused + 512 * jacobi + threads,
                     [&] { return new cuda::Simulator<Verlet, Lbvh>(c.garment, c.body, p); });
  std::size_t f = static_cast<std::size_t>(sim.frame());
  for (int k = 0; k < warm_up_frames(p); ++k) sim.step(c.poses[++f % c.poses.size()]);
  sim.synchronize();
  std::vector<double> device;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step(c.poses[++f % c.poses.size()]);
    sim.synchronize();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    device.push_back(sim.stats().total_ms);
  }
  std::sort(device.begin(), device.end());
  state.counters["vertices"] = sim.num_vertices();
  state.counters["device_ms"] = device.empty() ? 0.0 : device[device.size() / 2];
  state.counters["fused"] = sim.frame_path() == FramePath::fused ? 1 : 0;
  cuda::set_threads_per_block(0);
  cuda::set_query_lanes(default_lanes);
}
// range(0): the garment; range(1): fused, range(2): Jacobi, range(3): threads.
static void BM_RumbaFrame(benchmark::State& state) {
  rumba_frame(state, static_cast<int>(state.range(0)), state.range(1) != 0, state.range(2) != 0,
              static_cast<int>(state.range(3)), false);
}
BENCHMARK(BM_RumbaFrame)
    ->ArgNames({"garment", "fused", "jacobi", "threads"})
    ->Args({kSkirt7k, 0, 0, 0})->Args({kSkirt7k, 1, 0, 0})->Args({kSkirt7k, 0, 1, 0})->Args({kSkirt7k, 1, 1, 0})
    ->Args({kDress, 0, 0, 0})->Args({kDress, 1, 0, 0})->Args({kDress, 0, 1, 0})->Args({kDress, 1, 1, 0})
    ->Args({kSkirt100k, 0, 0, 0})->Args({kSkirt100k, 0, 1, 0})->Args({kSkirt100k, 1, 1, 0})
    ->Args({kSkirt1m, 0, 0, 0})->Args({kSkirt1m, 0, 1, 0})->Args({kSkirt2m, 0, 1, 0})
    // The fixed size of the first versions, against the automatic one.
    ->Args({kSkirt7k, 0, 0, 256})->Args({kSkirt7k, 0, 1, 256})->Args({kDress, 0, 0, 256})->Args({kDress, 0, 1, 256})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);
// The same frames with SimParams::face_collisions (multi-kernel path): its
// cost against BM_RumbaFrame's rows of the same run.
static void BM_RumbaFrameFaceCollisions(benchmark::State& state) {
  rumba_frame(state, static_cast<int>(state.range(0)), false, state.range(1) != 0, 0, true);
}
BENCHMARK(BM_RumbaFrameFaceCollisions)
    ->ArgNames({"garment", "jacobi"})
    ->Args({kSkirt7k, 0})->Args({kSkirt7k, 1})->Args({kDress, 0})->Args({kDress, 1})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);

// The multi-kernel frames with `lanes` threads a contact candidate's query
// (1: one thread a query), against each other in one run.
static void BM_RumbaFrameQueryLanes(benchmark::State& state) {
  rumba_frame(state, static_cast<int>(state.range(0)), false, state.range(1) != 0, 0, false,
              static_cast<int>(state.range(2)));
}
BENCHMARK(BM_RumbaFrameQueryLanes)
    ->ArgNames({"garment", "jacobi", "lanes"})
    ->ArgsProduct({{kSkirt7k, kDress}, {1, 0}, {1, 4, 8, 16, 32}})
    ->Args({kSkirt100k, 1, 1})->Args({kSkirt100k, 1, 8})->Args({kSkirt1m, 1, 1})->Args({kSkirt1m, 1, 8})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);

// The multi-kernel frames with the contact refreshes started `lead`
// iterations early (SimParams::refresh_lead) and no lag, against each other
// in one run.
static void BM_RumbaFrameRefreshLead(benchmark::State& state) {
  rumba_frame(state, static_cast<int>(state.range(0)), false, state.range(1) != 0, 0, false, 0,
              static_cast<int>(state.range(2)), 0);
}
BENCHMARK(BM_RumbaFrameRefreshLead)
    ->ArgNames({"garment", "jacobi", "lead"})
    ->ArgsProduct({{kSkirt7k, kDress}, {1, 0}, {0, 1, 2, 3, 4}})
    ->Args({kSkirt100k, 1, 0})->Args({kSkirt100k, 1, 2})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);

// The multi-kernel frames with the frame's first contact query answered
// beside its first `lag` iterations (SimParams::first_query_lag), alone and
// with the refreshes started `lead` early, against each other in one run.
static void BM_RumbaFrameFirstQueryLag(benchmark::State& state) {
  rumba_frame(state, static_cast<int>(state.range(0)), false, state.range(1) != 0, 0, false, 0,
              static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
}
BENCHMARK(BM_RumbaFrameFirstQueryLag)
    ->ArgNames({"garment", "jacobi", "lead", "lag"})
    ->ArgsProduct({{kSkirt7k, kDress}, {1, 0}, {0}, {0, 1, 2, 3, 4, 6, 8}})
    ->ArgsProduct({{kSkirt7k, kDress}, {1, 0}, {1, 4}, {0, 3, 5, 7}})
    ->Args({kSkirt100k, 1, 0, 0})->Args({kSkirt100k, 1, 0, 2})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);

// Times frames of a batch: prepare(f) readies frame f's input outside the
// timing, step(f) runs it; counters for both rates.
template <class Prepare, class Step>
static void time_batch(benchmark::State& state, cuda::BatchSimulator<Verlet>& batch, int pairs, int warm_up,
                       Prepare prepare, Step step) {
  std::size_t f = 0;
  for (int k = 0; k < warm_up; ++k) {
    prepare(++f);
    step(f);
  }
  batch.synchronize();
  std::vector<double> device;
  for (auto _ : state) {
    prepare(++f);
    const auto t0 = std::chrono::steady_clock::now();
    step(f);
    batch.synchronize();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    device.push_back(batch.last_frame_ms());
  }
  // The median is a frame that rebuilds no tree; the mean over whole
  // rebuild cycles (the batch benchmarks run 20 frames: two cycles of 10) is the
  // rate a batch keeps up, and the largest frame is a rebuild's.
  double device_sum = 0.0;
  for (double ms : device) device_sum += ms;
  std::sort(device.begin(), device.end());
  const double device_ms = device.empty() ? 0.0 : device[device.size() / 2];
  const double device_mean_ms = device.empty() ? 0.0 : device_sum / static_cast<double>(device.size());
  state.counters["fused"] = batch.fused() ? 1 : 0;
  state.counters["device_ms"] = device_ms;
  state.counters["device_pairs_per_s"] = device_ms > 0 ? pairs / (device_ms * 1e-3) : 0.0;
  state.counters["device_mean_ms"] = device_mean_ms;
  state.counters["device_max_ms"] = device.empty() ? 0.0 : device.back();
  state.counters["device_mean_pairs_per_s"] = device_mean_ms > 0 ? pairs / (device_mean_ms * 1e-3) : 0.0;
  state.counters["pairs_per_s"] = benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
}

// range(0) pairs of the 7K skirt on the mannequin in one BatchSimulator
// (fused: one launch a frame, more on rebuild frames). `pairs_per_s`:
// garment-frames a second from the host's time of a frame (the poses of
// every body converted and uploaded from the host each frame); `device_pairs_per_s`
// from the device time of the frame (BatchSimulator::last_frame_ms).
static void BM_RumbaBatch(benchmark::State& state) {
  const int pairs = static_cast<int>(state.range(0));
  const bench::RumbaCase& c = rumba(kSkirt7k);
  SimParams p = c.params;
  p.solver = state.range(1) ? Solver::jacobi : Solver::gauss_seidel;
  static std::map<long, std::unique_ptr<cuda::BatchSimulator<Verlet>>> batches;
  static std::map<long, double> build_s;
  const long key = 2 * pairs + state.range(1);
  auto& batch = cached(batches, key, [&] {
    return timed(&build_s[key], [&] {
      return new cuda::BatchSimulator<Verlet>(std::vector<Garment>(pairs, c.garment), std::vector<Body>(pairs, c.body), p);
    });
  });
  state.counters["build_s"] = build_s[key];  // the batch's construction, on the host
  // Each pair dances its own part of the sequence; the poses of a frame are
  // gathered before its timing starts.
  std::vector<MatrixX3f> poses(pairs);
  time_batch(
      state, batch, pairs, warm_up_frames(c.params),
      [&](std::size_t frame) {
        for (int k = 0; k < pairs; ++k) poses[k] = c.poses[(frame + 7 * k) % c.poses.size()];
      },
      [&](std::size_t) { batch.step(poses); });
}
BENCHMARK(BM_RumbaBatch)->ArgNames({"pairs", "jacobi"})->Args({132, 0})->Args({132, 1})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

// The joints of a batch of CesiumMan walks, frame by frame: pair p walks
// 5 p frames ahead of pair 0.
static std::vector<std::vector<std::vector<JointTransform>>> cesium_walks(const bench::RumbaCase& c, int pairs) {
  std::vector<std::vector<std::vector<JointTransform>>> ring;
  for (std::size_t k = 0; k < c.joints.size(); ++k) {
    std::vector<std::vector<JointTransform>> v;
    for (int p = 0; p < pairs; ++p) v.push_back(c.joints[(k + 5 * p) % c.joints.size()]);
    ring.push_back(v);
  }
  return ring;
}

// Times a batch of CesiumMan walks (cesium_walks).
static void time_cesium_walks(benchmark::State& state, cuda::BatchSimulator<Verlet>& batch,
                              const bench::RumbaCase& c, int pairs, int warm_up) {
  const auto ring = cesium_walks(c, pairs);
  time_batch(
      state, batch, pairs, warm_up, [](std::size_t) {},
      [&](std::size_t frame) { batch.step_skinned(ring[frame % ring.size()]); });
}

// range(0) pairs of CesiumMan (skinned glTF, 3,273 vertices) wearing a 7K
// skirt (56 x 128 vertices): only the joint transforms go to the GPU each
// frame (BatchSimulator::step_skinned), every body is skinned in its block.
// `lead`, `lag`: SimParams::refresh_lead and first_query_lag (-1: the solver's).
static void cesium_batch(benchmark::State& state, int pairs, int blocks_per_sm, bool jacobi, int lead = -1,
                         int lag = -1) {
  static const bench::RumbaCase c = bench::cesium_skirt(56, 128, 48);
  SimParams p = c.params;
  p.solver = jacobi ? Solver::jacobi : Solver::gauss_seidel;
  p.refresh_lead = lead;
  p.first_query_lag = lag;
  static std::map<long, std::unique_ptr<cuda::BatchSimulator<Verlet>>> batches;
  static std::map<long, double> build_s;
  const long key = 262144L * (lag + 1) + 16384L * (lead + 1) + 8 * pairs + 2 * blocks_per_sm + jacobi;
  auto& batch = cached(batches, key, [&] {
    auto* b = timed(&build_s[key], [&] {
      return new cuda::BatchSimulator<Verlet>(std::vector<Garment>(pairs, c.garment), std::vector<Body>(pairs, c.body), p);
    });
    b->set_blocks_per_sm(blocks_per_sm);
    return b;
  });
  state.counters["build_s"] = build_s[key];  // the batch's construction, on the host
  time_cesium_walks(state, batch, c, pairs, warm_up_frames(c.params));
}
static void BM_CesiumBatch(benchmark::State& state) {
  cesium_batch(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), state.range(2) != 0);
}
// Both solvers keep one position a vertex in shared memory (86 KB for the
// 7K skirt): two blocks fit a multiprocessor.
BENCHMARK(BM_CesiumBatch)->ArgNames({"pairs", "blocks_per_sm", "jacobi"})
    ->Args({528, 2, 0})->Args({1056, 1, 0})->Args({1056, 2, 0})->Args({1056, 1, 1})->Args({1056, 2, 1})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

// The 1,056-pair batch (one block a multiprocessor) with a given lead and
// lag: the fused kernel answers each query where it starts, so against
// BM_CesiumBatch's rows (the solver's lead and lag) these are what the
// schedule costs a block, which has no second stream.
static void BM_CesiumBatchQuerySchedule(benchmark::State& state) {
  cesium_batch(state, 1056, 1, state.range(0) != 0, static_cast<int>(state.range(1)),
               static_cast<int>(state.range(2)));
}
BENCHMARK(BM_CesiumBatchQuerySchedule)->ArgNames({"jacobi", "lead", "lag"})
    ->Args({0, 0, 0})->Args({1, 0, 0})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

// The CesiumMan batch (1,056 pairs, the default blocks a multiprocessor,
// Gauss-Seidel) with fewer iterations, refreshes or no feature points: the
// differences of device_mean_ms between rows split a block's frame into
// the parts a run-time parameter turns off, with no instrumented kernel.
// One substep: (25 iterations - 13) / 12; the two refreshes: refreshes 2 -
// 0; the feature points: 1 - 0; what iterations=1 leaves is the body's
// stages, the first query, one substep and the counts. The cloth's state
// differs from row to row, so each difference is an estimate.
static void BM_CesiumBatchParts(benchmark::State& state) {
  static const bench::RumbaCase c = bench::cesium_skirt(56, 128, 48);
  const int pairs = 1056;
  SimParams p = c.params;
  p.solver = Solver::gauss_seidel;
  p.iterations = static_cast<int>(state.range(0));
  p.contact_refreshes = static_cast<int>(state.range(1));
  p.feature_points = state.range(2) != 0;
  // One batch at a time (a row's repetitions run one after another): five
  // of 1,056 pairs need not all fit the device.
  static long key = -1;
  static std::unique_ptr<cuda::BatchSimulator<Verlet>> cached_batch;
  const long row = 1000 * state.range(0) + 10 * state.range(1) + state.range(2);
  if (key != row) {
    cached_batch.reset();
    cached_batch = std::make_unique<cuda::BatchSimulator<Verlet>>(std::vector<Garment>(pairs, c.garment),
                                                                  std::vector<Body>(pairs, c.body), p);
    key = row;
  }
  cuda::BatchSimulator<Verlet>& batch = *cached_batch;
  time_cesium_walks(state, batch, c, pairs, warm_up_frames(p));
}
BENCHMARK(BM_CesiumBatchParts)->ArgNames({"iterations", "refreshes", "feature_points"})
    ->Args({25, 2, 1})->Args({13, 2, 1})->Args({25, 0, 1})->Args({25, 2, 0})->Args({1, 0, 1})
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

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

// Reading every pair's feature points and contacts after a frame of the
// 1,056-pair CesiumMan batch (Gauss-Seidel): range(0) 0, one call of
// BatchSimulator::counts (one launch for all the pairs); 1, stats(k) for
// each pair (a launch and a copy each, and the trees' status). The host's
// time of the reads alone; each frame is stepped before its timing.
static void BM_CesiumBatchCounts(benchmark::State& state) {
  static const bench::RumbaCase c = bench::cesium_skirt(56, 128, 48);
  const int pairs = 1056;
  static std::unique_ptr<cuda::BatchSimulator<Verlet>> batch;
  if (!batch)
    batch = std::make_unique<cuda::BatchSimulator<Verlet>>(std::vector<Garment>(pairs, c.garment),
                                                           std::vector<Body>(pairs, c.body), c.params);
  static const auto ring = cesium_walks(c, pairs);
  static std::size_t f = 0;
  const bool each_pair = state.range(0) != 0;
  double contacts = 0;
  for (auto _ : state) {
    batch->step_skinned(ring[++f % ring.size()]);
    batch->synchronize();
    const auto t0 = std::chrono::steady_clock::now();
    long frame_contacts = 0;
    if (each_pair) {
      for (int k = 0; k < pairs; ++k) frame_contacts += batch->stats(k).contacts;
    } else {
      for (const FrameCounts& n : batch->counts()) frame_contacts += n.contacts;
    }
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    contacts += static_cast<double>(frame_contacts);
  }
  state.counters["contacts_per_frame"] = benchmark::Counter(contacts, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_CesiumBatchCounts)->ArgNames({"each_pair"})->Arg(0)->Arg(1)
    ->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);
