// A user's program: the CPU backend from the installed headers.
#include <cstdio>

#include "tryon/backends/cpu.hpp"
#include "tryon/procedural.hpp"
#include "tryon/simulator.hpp"

int main() {
  using namespace tryon;
  const TriMesh sphere = make_sphere({0, 0, 0}, 0.3f, 24, 12), cloth = make_grid(16, 16, 1.f, 1.f, 0.35f);
  Garment g{to_matrix(cloth.vertices), to_matrix(cloth.triangles), {}, {}, {}, {}};
  Body b{to_matrix(sphere.vertices), to_matrix(sphere.triangles)};
  Simulator<CpuBackend, Verlet, Lbvh> sim(g, b, SimParams{});
  for (int f = 0; f < 10; ++f) sim.step(b.rest_vertices);
  const QualityMetrics q = sim.measure();
  std::printf("downstream cpu: %d vertices, %d inside, finite %d\n", q.vertices, q.inside, q.finite);
  return q.finite && q.inside == 0 ? 0 : 1;
}
