// Inputs shared by the benchmarks: triangle soups and a body-and-garment scene.
#pragma once

#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/bvh_cases.hpp"
#include "tryon/simulator.hpp"

namespace bench {
using namespace tryon;

// A capsule-and-sphere "body" (about `tris` triangles) and a tube "garment"
// of about `verts` vertices around it, just outside the surface.
struct Scene {
  Garment garment;
  Body body;
  TriMesh body_mesh;
};

inline Scene make_scene(int body_tris, int garment_verts) {
  Scene s;
  // Torso: a vertical capsule built from the x-capsule, rotated.
  const int slices = std::max(8, static_cast<int>(std::sqrt(body_tris / 2.0)));
  TriMesh torso = make_capsule(-0.3f, 0.3f, 0.15f, {0.f, 0.f, 0.f}, slices, slices / 2);
  // Along y, centred at 1.1 m; (x, y, z) -> (y, x, -z) is a rotation, so the faces stay outward.
  for (Vec3& v : torso.vertices) v = {v.y, v.x + 1.1f, -v.z};
  s.body_mesh = torso;
  s.body = Body{to_matrix(torso.vertices), to_matrix(torso.triangles)};
  // Garment: a tube of radius 0.17 m around the torso, 0.5 m long.
  const int around = std::max(8, static_cast<int>(std::sqrt(garment_verts * 3.0)));
  const int rows = std::max(2, garment_verts / around);
  TriMesh tube;
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < around; ++k) {
      const float a = 6.2831853f * k / around;
      tube.vertices.push_back({0.17f * std::cos(a), 0.85f + 0.5f * r / (rows - 1), 0.17f * std::sin(a)});
    }
  for (int r = 0; r + 1 < rows; ++r)
    for (int k = 0; k < around; ++k) {
      const int a = r * around + k, b = r * around + (k + 1) % around, c = a + around, d = b + around;
      tube.triangles.push_back({a, b, d});
      tube.triangles.push_back({a, d, c});
    }
  s.garment.positions = to_matrix(tube.vertices);
  s.garment.triangles = to_matrix(tube.triangles);
  // The top row hangs from the shoulders.
  for (int k = 0; k < around; ++k) s.garment.pinned.push_back((rows - 1) * around + k);
  return s;
}

// The frame's stage times (FrameStats) summed over a benchmark's
// iterations, reported as their means.
struct StageTimes {
  double dbvh = 0, feature_points = 0, sbvh = 0, iterations = 0;
  void add(const FrameStats& s) {
    dbvh += s.dbvh_ms;
    feature_points += s.feature_points_ms;
    sbvh += s.sbvh_ms;
    iterations += s.iterations_ms;
  }
  void report(benchmark::State& state, int vertices) const {
    const double n = static_cast<double>(state.iterations());
    state.counters["vertices"] = vertices;
    state.counters["dbvh_ms"] = dbvh / n;
    state.counters["features_ms"] = feature_points / n;
    state.counters["sbvh_ms"] = sbvh / n;
    state.counters["iter_ms"] = iterations / n;
  }
};

// The body at frame f of a sway: each vertex moves sideways and bobs.
inline MatrixX3f body_pose(const Scene& s, int f) {
  MatrixX3f v = s.body.rest_vertices;
  const float dx = 0.03f * std::sin(0.3f * f), dy = 0.01f * std::sin(0.5f * f);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    v(i, 0) += dx * (v(i, 1) - 0.6f);
    v(i, 1) += dy;
  }
  return v;
}

}  // namespace bench
