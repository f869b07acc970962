// The two constraint solvers (SimParams::solver) side by side on the CPU:
// a cloth hanging from two corners, one hanging from a row, and one draped on
// a sphere; each row gives the edge strain and the frame time.
//   example_compare_solvers [iterations]   (default 25)
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "tryon/backends/cpu.hpp"
#include "tryon/procedural.hpp"
#include "tryon/simulator.hpp"

using namespace tryon;
using Sim = Simulator<CpuBackend, Verlet, Lbvh>;

namespace {
Garment garment_of(const TriMesh& m) {
  Garment g;
  g.positions = to_matrix(m.vertices);
  g.triangles = to_matrix(m.triangles);
  return g;
}

void report(const char* scene, const SimParams& p, Sim& sim, const MatrixX3f& body, int frames) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) sim.step(body);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames;
  const QualityMetrics q = sim.measure();
  std::printf("%-22s %-13s %10.2f %11.3f %10.2f %10.2f %7d %9.2f %s\n", scene, solver_name(p.solver),
              p.relaxation_in_effect(), 100 * q.mean_strain, 100 * q.strain_p99, 100 * q.max_strain, q.inside,
              ms, q.finite ? "" : "NaN");
}
}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const long iterations = argc > 1 ? std::strtol(argv[1], &end, 10) : 25;
  if (argc > 2 || (argc > 1 && *end != '\0') || iterations < 1 || iterations > 10000) {
    std::fprintf(stderr, "usage: example_compare_solvers [iterations, 1 to 10000]\n");
    return 2;
  }
  std::printf("%ld iterations a frame\n%-22s %-13s %10s %11s %10s %10s %7s %9s\n", iterations, "scene", "solver",
              "relaxation", "strain mean", "p99 (%)", "max (%)", "inside", "ms/frame");
  for (Solver solver : {Solver::gauss_seidel, Solver::jacobi}) {
    SimParams p;
    p.solver = solver;
    p.iterations = static_cast<int>(iterations);
    const MatrixX3f no_body(0, 3);
    {
      const int n = 20;
      Garment g = garment_of(make_grid(n, n, 0.5f, 0.5f, 1.0f));
      g.pinned = {0, n};  // two corners
      Sim sim(g, Body{}, p);
      report("hanging, 2 corners", p, sim, no_body, 150);
    }
    {
      const int n = 64;
      Garment g = garment_of(make_grid(n, n, 1.0f, 1.0f, 1.0f));
      for (int i = 0; i <= n; ++i) g.pinned.push_back(i);  // the first row
      Sim sim(g, Body{}, p);
      report("hanging, a row", p, sim, no_body, 60);
    }
    {
      const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 48, 24);
      const Body body{to_matrix(sphere.vertices), to_matrix(sphere.triangles)};
      Sim sim(garment_of(make_grid(40, 40, 1.0f, 1.0f, 0.35f)), body, p);
      report("draped on a sphere", p, sim, body.rest_vertices, 60);
    }
  }
  return 0;
}
