#include <catch2/catch.hpp>

#include "scenarios.hpp"
#include "tryon/backends/cpu.hpp"

using namespace tryon;
using CpuVerlet = Simulator<CpuBackend, Verlet, Lbvh>;
using CpuXpbd = Simulator<CpuBackend, Xpbd, Lbvh>;
using CpuBrute = Simulator<CpuBackend, Verlet, BruteForce>;

TEST_CASE("cpu: free fall matches g t^2 / 2", "[sim]") {
  scenarios::free_fall<CpuVerlet>();
  scenarios::free_fall<CpuXpbd>();
}
TEST_CASE("cpu: hanging cloth keeps its pins and settles", "[sim]") { scenarios::hanging_cloth<CpuVerlet>(); }
TEST_CASE("cpu: hanging cloth with XPBD", "[sim]") { scenarios::hanging_cloth<CpuXpbd>(); }
TEST_CASE("cpu: drape on a sphere leaves nothing inside", "[sim]") { scenarios::drape_sphere<CpuVerlet>(); }
TEST_CASE("cpu: drape on a box leaves nothing inside", "[sim]") { scenarios::drape_box<CpuVerlet>(); }
TEST_CASE("cpu: feature points stop tunnelling under fast motion", "[sim]") {
  const auto with = scenarios::fast_motion<CpuVerlet>(true);
  const auto without = scenarios::fast_motion<CpuVerlet>(false);
  INFO("with feature points: lowest " << with.lowest_over_plate << " inside " << with.max_inside);
  INFO("without: below " << without.below_plate << " inside " << without.max_inside << " with: below " << with.below_plate);
  REQUIRE(with.feature_points > 0);
  REQUIRE(with.max_inside == 0);
  REQUIRE(with.lowest_over_plate > 0.f);
  // Without them the plate passes through: cloth ends up under its top.
  REQUIRE(without.feature_points == 0);
  REQUIRE(without.below_plate > 200);  // of 625: the plate went through the cloth
}
TEST_CASE("cpu: attached vertices follow the body", "[sim]") { scenarios::attachment<CpuVerlet>(); }
TEST_CASE("cpu: two runs are bitwise equal", "[sim]") { scenarios::determinism<CpuVerlet>(); }
TEST_CASE("cpu: bad input gives clear errors", "[sim]") { scenarios::bad_input<CpuVerlet>(); }

TEST_CASE("cpu: the LBVH and brute-force policies give the same simulation", "[sim]") {
  using namespace scenarios;
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 24, 12);
  const TriMesh cloth = make_grid(20, 20, 1.0f, 1.0f, 0.32f);
  CpuVerlet a(garment_of(cloth), body_of(sphere), SimParams{});
  CpuBrute b(garment_of(cloth), body_of(sphere), SimParams{});
  for (int f = 0; f < 6; ++f) {
    const MatrixX3f body = moved(sphere, {0.f, 0.01f * f, 0.f});
    a.step(body);
    b.step(body);
    REQUIRE(a.feature_point_triangles() == b.feature_point_triangles());
    REQUIRE(a.contact_triangles() == b.contact_triangles());
  }
  const MatrixX3f xa = a.positions(), xb = b.positions();
  REQUIRE(std::memcmp(xa.data(), xb.data(), sizeof(float) * xa.size()) == 0);
}
