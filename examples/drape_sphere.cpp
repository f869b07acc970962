// The smallest use of the library: a cloth square falls on a sphere.
#include <cstdio>

#include "tryon/backends/cpu.hpp"
#include "tryon/procedural.hpp"
#include "tryon/simulator.hpp"

int main() {
  using namespace tryon;
  const TriMesh sphere = make_sphere({0, 0, 0}, 0.3f, 48, 24);
  const TriMesh cloth = make_grid(60, 60, 1.0f, 1.0f, 0.35f);
  Garment garment;
  garment.positions = to_matrix(cloth.vertices);
  garment.triangles = to_matrix(cloth.triangles);
  const Body body{to_matrix(sphere.vertices), to_matrix(sphere.triangles)};

  SimParams params;  // 25 iterations a frame, 4 mm thickness, cotton
  Simulator<CpuBackend, Verlet, Lbvh> sim(garment, body, params);
  for (int frame = 1; frame <= 50; ++frame) sim.step(body.rest_vertices);  // a static body

  const FrameStats& s = sim.stats();
  const QualityMetrics q = sim.measure();
  std::printf("frame %d: %.2f ms (%d contacts); inside %d, max strain %.1f %%, mean strain %.2f %%\n", s.frame,
              s.total_ms, s.contacts, q.inside, 100 * q.max_strain, 100 * q.mean_strain);
  return q.finite ? 0 : 1;
}
