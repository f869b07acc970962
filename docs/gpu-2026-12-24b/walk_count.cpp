// A diagnostic, not part of the library: how far walk_to_nearest walks in the
// frames of the CesiumMan 7K skirt (the batch benchmark's pair), on the CPU.
// Needs walk-count.patch's counters: build it against a copy of include/ with
// the patch applied (README.md beside this file has the commands).
//   walk_count [frames, default 20] [jacobi: 0 or 1]
// Counts frames 11 and after.
#include <cstdio>
#include <cstdlib>
#include "bench_rumba.hpp"
#include "tryon/backends/cpu.hpp"
using namespace tryon;
int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 20;
  const bool jacobi = argc > 2 && std::atoi(argv[2]) != 0;
  bench::RumbaCase c = bench::cesium_skirt(56, 128, 48);
  SimParams p = c.params;
  p.solver = jacobi ? Solver::jacobi : Solver::gauss_seidel;
  Simulator<CpuBackend, Verlet, Lbvh> sim(c.garment, c.body, p);
  const long n = c.garment.positions.rows();
  std::printf("vertices %ld, iterations %d, solver %s\n", n, p.iterations, jacobi ? "jacobi" : "gauss_seidel");
  for (int f = 1; f <= frames; ++f) {
    if (f == 11) {  // count frames 11.. only: past the start
      walkstat::calls = 0; walkstat::neighbor_loads = 0; walkstat::moved = 0;
      for (auto& s : walkstat::steps) s = 0;
    }
    sim.step_skinned(c.joints[static_cast<std::size_t>(f) % c.joints.size()]);
  }
  const int counted = frames - 10;
  const double calls = walkstat::calls.load();
  std::printf("frames counted %d: walks %.0f a frame (%.2f a vertex a frame), %.3f neighbour corner loads a walk, %.3f of walks moved\n",
              counted, calls / counted, calls / counted / n, walkstat::neighbor_loads.load() / calls, walkstat::moved.load() / calls);
  for (int s = 0; s <= 8; ++s) std::printf("  walks with %d moves: %.4f\n", s, walkstat::steps[s].load() / calls);
  const QualityMetrics q = sim.measure();
  std::printf("inside %d, finite %d\n", q.inside, q.finite);
}
