#include <catch2/catch.hpp>
#include <cmath>

#include "tryon/geometry.hpp"

using namespace tryon;

TEST_CASE("aabb merge, overlap and distance", "[geometry]") {
  const Aabb a{{0, 0, 0}, {1, 1, 1}}, b{{0.5f, 0.5f, 0.5f}, {2, 2, 2}}, c{{1.5f, 0, 0}, {2, 1, 1}};
  REQUIRE(overlaps(a, b));
  REQUIRE_FALSE(overlaps(a, c));
  const Aabb m = merge(a, c);
  REQUIRE(m.lo == Vec3{0, 0, 0});
  REQUIRE(m.hi == Vec3{2, 1, 1});
  REQUIRE(contains(m, a));
  REQUIRE(is_empty(empty_aabb()));
  REQUIRE(merge(empty_aabb(), a).lo == a.lo);
  REQUIRE(distance_squared(a, {0.5f, 0.5f, 0.5f}) == 0.f);
  REQUIRE(distance_squared(a, {3, 1, 1}) == Approx(4.f));
  REQUIRE(distance_squared(a, {2, 2, 1}) == Approx(2.f));
}

TEST_CASE("Morton codes interleave x, y, z from the top bit", "[geometry]") {
  REQUIRE(morton30({0, 0, 0}) == 0u);
  // The largest cell has all 30 bits set.
  REQUIRE(morton30({1, 1, 1}) == 0x3fffffffu);
  // x takes the highest bit of each triple: cell (1,0,0) is 0b100.
  REQUIRE(morton30({1.5f / 1024, 0, 0}) == 4u);
  REQUIRE(morton30({0, 1.5f / 1024, 0}) == 2u);
  REQUIRE(morton30({0, 0, 1.5f / 1024}) == 1u);
  REQUIRE(morton30({0.5f, 0, 0}) == (1u << 29));
  REQUIRE(morton63({1, 1, 1}) == 0x7fffffffffffffffull);
  REQUIRE(morton63({0.5f, 0, 0}) == (1ull << 62));
  REQUIRE(morton63({0, 0, 1.5f / 2097152}) == 1ull);
  // NaN and out-of-range inputs clamp instead of overflowing.
  REQUIRE(morton30({-5.f, 7.f, std::nanf("")}) == morton30({0.f, 1.f, 0.f}));
}

TEST_CASE("closest point on a triangle: every region", "[geometry]") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  using F = TriangleFeature;
  auto cp = closest_point_on_triangle({0.25f, 0.25f, 2.f}, a, b, c);
  REQUIRE(cp.feature == F::face);
  REQUIRE(cp.point.x == Approx(0.25f));
  REQUIRE(cp.point.z == Approx(0.f));
  REQUIRE(cp.u + cp.v + cp.w == Approx(1.f));
  REQUIRE(closest_point_on_triangle({-1, -1, 0}, a, b, c).feature == F::vertex_a);
  REQUIRE(closest_point_on_triangle({2, -0.5f, 0}, a, b, c).feature == F::vertex_b);
  REQUIRE(closest_point_on_triangle({-0.2f, 3, 1}, a, b, c).feature == F::vertex_c);
  cp = closest_point_on_triangle({0.5f, -1, 0}, a, b, c);
  REQUIRE(cp.feature == F::edge_ab);
  REQUIRE(cp.point.x == Approx(0.5f));
  cp = closest_point_on_triangle({1, 1, 0}, a, b, c);
  REQUIRE(cp.feature == F::edge_bc);
  REQUIRE(cp.point.x == Approx(0.5f));
  REQUIRE(cp.point.y == Approx(0.5f));
  REQUIRE(closest_point_on_triangle({-1, 0.5f, 0}, a, b, c).feature == F::edge_ca);
}

TEST_CASE("closest point on degenerate triangles is finite and right", "[geometry]") {
  // Collinear: the closest point is on the segment.
  const auto cp = closest_point_on_triangle({0.5f, 1, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0});
  REQUIRE(is_finite(cp.point));
  REQUIRE(cp.point.x == Approx(0.5f));
  REQUIRE(cp.point.y == Approx(0.f));
  // All three corners coincide.
  const auto pt = closest_point_on_triangle({1, 2, 3}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1});
  REQUIRE(pt.point == Vec3{1, 1, 1});
  REQUIRE(triangle_normal({1, 1, 1}, {1, 1, 1}, {1, 1, 1}) == Vec3{0, 0, 0});
}

TEST_CASE("triangle normals and corner angles", "[geometry]") {
  const Vec3 n = triangle_normal({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  REQUIRE(n == Vec3{0, 0, 1});
  REQUIRE(corner_angle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}) == Approx(3.14159265f / 2));
  REQUIRE(corner_angle({1, 0, 0}, {0, 0, 0}, {0, 1, 0}) == Approx(3.14159265f / 4));
}

TEST_CASE("swept box covers both poses", "[geometry]") {
  const Aabb b = swept_triangle_aabb({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {1, 0, 2}, {0, 1, 3});
  REQUIRE(b.lo == Vec3{0, 0, 0});
  REQUIRE(b.hi == Vec3{1, 1, 3});
}

TEST_CASE("point in the prism a triangle sweeps", "[geometry]") {
  // A triangle in z = 0 moving up to z = 0.1; front is +z.
  const Vec3 a0{0, 0, 0}, b0{1, 0, 0}, c0{0, 1, 0};
  const Vec3 up{0, 0, 0.1f};
  const float thick = 0.01f;
  float h = 0;
  // Between the two poses: hit, with its height above the old plane.
  REQUIRE(in_swept_prism({0.2f, 0.2f, 0.05f}, a0, b0, c0, a0 + up, b0 + up, c0 + up, thick, h));
  REQUIRE(h == Approx(0.05f));
  // Above the new pose (beyond the thickness): no hit.
  REQUIRE_FALSE(in_swept_prism({0.2f, 0.2f, 0.2f}, a0, b0, c0, a0 + up, b0 + up, c0 + up, thick, h));
  // Outside the triangle's footprint: no hit.
  REQUIRE_FALSE(in_swept_prism({0.8f, 0.8f, 0.05f}, a0, b0, c0, a0 + up, b0 + up, c0 + up, thick, h));
  // Behind the old pose (the body's inside): no hit.
  REQUIRE_FALSE(in_swept_prism({0.2f, 0.2f, -0.05f}, a0, b0, c0, a0 + up, b0 + up, c0 + up, thick, h));
  // A triangle moving away: no hit.
  REQUIRE_FALSE(in_swept_prism({0.2f, 0.2f, 0.005f}, a0 + up, b0 + up, c0 + up, a0, b0, c0, thick, h));
  // A resting triangle does not hit a point lying on it.
  REQUIRE_FALSE(in_swept_prism({0.2f, 0.2f, 0.005f}, a0, b0, c0, a0, b0, c0, thick, h));
}

TEST_CASE("barycentric projection (Eq. 1)", "[geometry]") {
  float u, v, w;
  REQUIRE(project_barycentric({0.25f, 0.5f, 7.f}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, u, v, w));
  REQUIRE(u == Approx(0.25f));
  REQUIRE(v == Approx(0.25f));
  REQUIRE(w == Approx(0.5f));
  REQUIRE_FALSE(project_barycentric({0, 0, 1}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}, u, v, w));
}
