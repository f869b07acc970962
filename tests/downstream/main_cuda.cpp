// A user's program built with g++ that reaches the GPU through tryon::cuda.
#include <cstdio>
#include <string>

#include "tryon/cuda.hpp"
#include "tryon/procedural.hpp"

int main() {
  using namespace tryon;
  std::string why;
  if (!cuda::available(&why)) {
    // No GPU here: the library says so clearly, and constructing a simulator throws.
    std::printf("downstream cuda: no device (%s)\n", why.c_str());
    try {
      const TriMesh cloth = make_grid(4, 4, 1.f, 1.f, 0.f);
      cuda::Simulator<Verlet> sim(Garment{to_matrix(cloth.vertices), to_matrix(cloth.triangles), {}, {}, {}, {}},
                                  Body{}, SimParams{});
      return 1;
    } catch (const BackendError& e) {
      std::printf("downstream cuda: BackendError as expected: %s\n", e.what());
      return 0;
    }
  }
  const TriMesh sphere = make_sphere({0, 0, 0}, 0.3f, 24, 12), cloth = make_grid(16, 16, 1.f, 1.f, 0.35f);
  Body b{to_matrix(sphere.vertices), to_matrix(sphere.triangles)};
  cuda::Simulator<Verlet> sim(Garment{to_matrix(cloth.vertices), to_matrix(cloth.triangles), {}, {}, {}, {}}, b,
                              SimParams{});
  for (int f = 0; f < 10; ++f) sim.step(b.rest_vertices);
  const QualityMetrics q = sim.measure();
  std::printf("downstream cuda on %s: %d inside, finite %d\n", cuda::device_name().c_str(), q.inside, q.finite);
  return q.finite && q.inside == 0 ? 0 : 1;
}
