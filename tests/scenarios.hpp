// Simulator test cases written once and run on every backend: the CPU tests
// instantiate them with tryon::Simulator<CpuBackend, ...>, the `cuda` tests
// with tryon::cuda::Simulator<...>.
#pragma once

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>

#include "tryon/procedural.hpp"
#include "tryon/simulator.hpp"
#include "tryon/skinning.hpp"

namespace scenarios {
using namespace tryon;

inline SimParams with_solver(SimParams p, Solver s) {
  p.solver = s;
  return p;
}
inline SimParams jacobi_params() { return with_solver(SimParams{}, Solver::jacobi); }

inline Garment garment_of(const TriMesh& m) {
  Garment g;
  g.positions = to_matrix(m.vertices);
  g.triangles = to_matrix(m.triangles);
  return g;
}
inline Body body_of(const TriMesh& m) {
  Body b;
  b.rest_vertices = to_matrix(m.vertices);
  b.triangles = to_matrix(m.triangles);
  return b;
}
// The vertices with a triangle (>= 0) in a list of feature-point or
// contact triangles: what FrameCounts counts.
inline int count_marked(const std::vector<int>& triangles) {
  return static_cast<int>(std::count_if(triangles.begin(), triangles.end(), [](int t) { return t >= 0; }));
}
inline MatrixX3f moved(const TriMesh& m, Vec3 d) {
  TriMesh c = m;
  translate(c, d);
  return to_matrix(c.vertices);
}

// The scene of the cases that run two simulators side by side: a 1 m cloth
// just above a 0.3 m sphere, which rises 6 mm a frame into it.
struct RisingSphere {
  TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 32, 16);
  TriMesh cloth = make_grid(40, 40, 1.0f, 1.0f, 0.305f);
  MatrixX3f pose(int frame) const { return moved(sphere, {0.f, 0.006f * frame, 0.f}); }
};

// Free fall with no body: positions follow y0 - g t^2 / 2, up to Verlet's
// start-up offset of g h t / 2.
template <class Sim>
void free_fall(SimParams p = SimParams{}) {
  const TriMesh cloth = make_grid(10, 10, 0.5f, 0.5f, 1.0f);
  p.material.damping = 0.f;
  Sim sim(garment_of(cloth), Body{}, p);
  const int frames = 25;
  for (int f = 0; f < frames; ++f) sim.step(MatrixX3f(0, 3));
  const double t = frames * p.frame_dt, h = p.frame_dt / p.iterations, g = 9.81;
  const MatrixX3f x = sim.positions();
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double expected = 1.0 - 0.5 * g * t * t;
    REQUIRE(std::abs(x(i, 1) - expected) <= 0.5 * g * h * t + 1e-3);
    REQUIRE(x(i, 0) == Approx(cloth.vertices[i].x).margin(1e-5));
  }
  const QualityMetrics q = sim.measure();
  REQUIRE(q.finite);
  REQUIRE(q.max_strain < 1e-3);
}

// A cloth pinned at two corners: pins stay exactly, strain stays bounded and
// the motion settles.
template <class Sim>
void hanging_cloth(const SimParams& p = SimParams{}) {
  const int n = 20;
  const TriMesh cloth = make_grid(n, n, 0.5f, 0.5f, 1.0f);
  Garment g = garment_of(cloth);
  g.pinned = {0, n};  // the two corners of the first row
  Sim sim(g, Body{}, p);
  double early_energy = 0;
  for (int f = 0; f < 150; ++f) {
    sim.step(MatrixX3f(0, 3));
    if (f == 10) early_energy = sim.measure().kinetic_energy;
  }
  const MatrixX3f x = sim.positions();
  for (int v : g.pinned)
    for (int k = 0; k < 3; ++k) REQUIRE(x(v, k) == g.positions(v, k));
  const QualityMetrics q = sim.measure();
  REQUIRE(q.finite);
  // The corners next to the pins carry the whole weight: strain peaks there.
  REQUIRE(q.max_strain < 0.35);
  REQUIRE(q.mean_strain < 0.03);
  REQUIRE(q.kinetic_energy < 0.2 * early_energy);
  REQUIRE(q.max_speed < 2.0);  // still swinging a little, but nothing exploded
  // It hangs: the free corner fell well below the pins.
  REQUIRE(x(n * (n + 1) + n, 1) < 0.7f);
}

// Long-range attachments: the same hanging cloth stretches less with them.
template <class Sim>
void long_range_attachments() {
  const int n = 30;
  const TriMesh cloth = make_grid(n, n, 0.6f, 0.6f, 1.0f);
  Garment g = garment_of(cloth);
  for (int i = 0; i <= n; ++i) g.pinned.push_back(i);  // the whole first row
  auto run = [&](bool lra) {
    SimParams p;
    p.long_range_attachments = lra;
    Sim sim(g, Body{}, p);
    for (int f = 0; f < 60; ++f) sim.step(MatrixX3f(0, 3));
    return sim.measure();
  };
  const QualityMetrics with = run(true), without = run(false);
  INFO("mean strain with LRA " << with.mean_strain << ", without " << without.mean_strain);
  REQUIRE(with.finite);
  REQUIRE(with.mean_strain < 0.75 * without.mean_strain);
  REQUIRE(with.max_strain <= without.max_strain);
}

template <class Sim>
void drape_on(const TriMesh& body_mesh, float cloth_height, double max_depth_allowed) {
  const TriMesh cloth = make_grid(40, 40, 1.0f, 1.0f, cloth_height);
  SimParams p;
  Sim sim(garment_of(cloth), body_of(body_mesh), p);
  const Body b = body_of(body_mesh);
  for (int f = 0; f < 60; ++f) sim.step(b.rest_vertices);
  const QualityMetrics q = sim.measure();
  REQUIRE(q.finite);
  REQUIRE(q.inside == 0);
  REQUIRE(q.max_depth <= max_depth_allowed);
  REQUIRE(sim.stats().contacts > 100);  // it lies on the body
  REQUIRE(q.mean_strain < 0.03);
}

template <class Sim>
void drape_sphere() {
  drape_on<Sim>(make_sphere({0.f, 0.f, 0.f}, 0.3f, 48, 24), 0.35f, 0.0);
}
template <class Sim>
void drape_box() {
  drape_on<Sim>(make_box({-0.25f, -0.3f, -0.25f}, {0.25f, 0.3f, 0.25f}, 8), 0.35f, 0.0);
}

// A thin plate rises through a cloth lying on it at 2.5 cm a frame (over 5x
// the thickness, and most of the plate's 3 cm). Returns the lowest height of
// the cloth vertices over the plate, relative to the plate's top, and the
// largest count of inside vertices over the frames.
struct FastMotionResult {
  float lowest_over_plate;
  int max_inside;
  int feature_points;
  int below_plate;  // cloth vertices that ended under the plate's top
};
template <class Sim>
FastMotionResult fast_motion(bool feature_points) {
  const float half = 0.125f, thick = 0.03f;
  const TriMesh plate = make_box({-half, -thick, -half}, {half, 0.f, half}, 6);
  const TriMesh cloth = make_grid(24, 24, 0.3f, 0.3f, 0.006f);
  SimParams p;
  p.feature_points = feature_points;
  Sim sim(garment_of(cloth), body_of(plate), p);
  FastMotionResult r{1e9f, 0, 0, 0};
  const float speed = 0.025f;
  REQUIRE(speed >= 5 * p.thickness);
  float top = 0.f;
  for (int f = 1; f <= 6; ++f) {
    top = speed * f;
    sim.step(moved(plate, {0.f, top, 0.f}));
    r.max_inside = std::max(r.max_inside, sim.measure().inside);
    r.feature_points += sim.stats().feature_points;
  }
  const MatrixX3f x = sim.positions();
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (std::abs(x(i, 0)) < half - 0.01f && std::abs(x(i, 2)) < half - 0.01f)
      r.lowest_over_plate = std::min(r.lowest_over_plate, x(i, 1) - top);
    if (x(i, 1) < top - thick) ++r.below_plate;
  }
  return r;
}

// Attached vertices follow a translating and rotating box exactly.
template <class Sim>
void attachment() {
  const TriMesh box = make_box({-0.1f, -0.1f, -0.1f}, {0.1f, 0.1f, 0.1f}, 2);
  TriMesh cloth = make_grid(8, 8, 0.3f, 0.3f, 0.15f);
  Garment g = garment_of(cloth);
  // Bind the first row of the cloth to box triangle 0 at fixed weights.
  for (int i = 0; i <= 8; ++i) {
    const float u = 0.2f + 0.05f * (i % 3), v = 0.3f, w = 1.f - u - v;
    g.attachments.push_back({i, static_cast<int>(i % 4), u, v, w, 0.01f});
  }
  SimParams p;
  Sim sim(g, body_of(box), p);
  for (int f = 1; f <= 10; ++f) {
    const float angle = 0.1f * f;
    MatrixX3f bv(box.vertices.size(), 3);
    for (std::size_t k = 0; k < box.vertices.size(); ++k) {
      const Vec3 v = box.vertices[k];
      const Vec3 r{std::cos(angle) * v.x - std::sin(angle) * v.z, v.y, std::sin(angle) * v.x + std::cos(angle) * v.z};
      bv.row(k) << r.x + 0.02f * f, r.y, r.z;
    }
    sim.step(bv);
    const MatrixX3f x = sim.positions();
    for (const Attachment& a : g.attachments) {
      const Tri t = box.triangles[a.triangle];
      auto V = [&](int k) { return Vec3{bv(k, 0), bv(k, 1), bv(k, 2)}; };
      const Vec3 n = triangle_normal(V(t.a), V(t.b), V(t.c));
      const Vec3 e = V(t.a) * a.u + V(t.b) * a.v + V(t.c) * a.w + n * a.offset;
      REQUIRE(x(a.vertex, 0) == Approx(e.x).margin(1e-5));
      REQUIRE(x(a.vertex, 1) == Approx(e.y).margin(1e-5));
      REQUIRE(x(a.vertex, 2) == Approx(e.z).margin(1e-5));
    }
  }
}

// Attached vertices bound `bound_height` above the top of a lower box end
// `depth` inside an upper box that comes down onto them; each substep pushes
// them back out below it. In a crease (depth under the thickness), the
// contact candidates must be found where each substep places them, not where
// the push left them (nearer the lower box), or the last substep's collision
// tests the lower box alone and leaves them inside the upper one. A limb
// (deeper than the thickness, the binding's offset off the lower box): the
// candidate search must reach as far as the binding does.
template <class Sim>
void attached_under_box(float bound_height, float depth, bool deeper_than_thickness, const SimParams& base) {
  const TriMesh lower = make_box({-0.1f, -0.1f, -0.1f}, {0.1f, 0.f, 0.1f}, 2);
  auto bodies = [&](float upper_bottom) {
    TriMesh m = lower;
    const TriMesh upper = make_box({-0.1f, upper_bottom, -0.1f}, {0.1f, upper_bottom + 0.1f, 0.1f}, 2);
    const int base_index = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), upper.vertices.begin(), upper.vertices.end());
    for (Tri t : upper.triangles) m.triangles.push_back({t.a + base_index, t.b + base_index, t.c + base_index});
    return m;
  };
  const TriMesh apart = bodies(bound_height + 0.01f), closed = bodies(bound_height - depth);
  const TriMesh cloth = make_grid(4, 4, 0.08f, 0.08f, bound_height);
  Garment g = garment_of(cloth);
  // Bind every cloth vertex to the lower box's top face (normal +y) under it.
  for (int i = 0; i < static_cast<int>(cloth.vertices.size()); ++i) {
    const Vec3 p = cloth.vertices[i];
    for (int t = 0; t < static_cast<int>(lower.triangles.size()); ++t) {
      const Tri f = lower.triangles[t];
      const Vec3 a = lower.vertices[f.a], b = lower.vertices[f.b], c = lower.vertices[f.c];
      float u, v, w;
      if (triangle_normal(a, b, c).y < 0.99f || !project_barycentric(p, a, b, c, u, v, w)) continue;
      if (u < 0.f || v < 0.f || w < 0.f) continue;
      g.attachments.push_back({i, t, u, v, w, bound_height});
      break;
    }
  }
  REQUIRE(g.attachments.size() == cloth.vertices.size());
  SimParams p = base;
  p.thickness = 0.004f;
  REQUIRE((depth > p.thickness) == deeper_than_thickness);  // a crease or a limb, as named
  Sim sim(g, body_of(apart), p);
  sim.step(to_matrix(apart.vertices));
  REQUIRE(sim.measure().inside == 0);
  for (int f = 0; f < 3; ++f) {
    sim.step(to_matrix(closed.vertices));
    const QualityMetrics q = sim.measure();
    REQUIRE(q.finite);
    REQUIRE(q.inside == 0);
    // Pushed out below the upper box, still above the lower one.
    const MatrixX3f x = sim.positions();
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      REQUIRE(x(i, 1) > 0.f);
      REQUIRE(x(i, 1) < bound_height - depth);
    }
  }
}
template <class Sim>
void attached_crease(const SimParams& base = SimParams{}) {
  attached_under_box<Sim>(0.002f, 0.0005f, false, base);  // 0.5 mm: under the 4 mm thickness
}
template <class Sim>
void attached_limb(const SimParams& base = SimParams{}) {
  attached_under_box<Sim>(0.02f, 0.015f, true, base);  // 15 mm inside, 5 mm above the lower box
}

// A sharp ridge (a prism 6 cm wide and 6 cm high, its top edge along x)
// rises 3.5 cm from under a cloth of 4 cm squares (no gravity), its top edge
// halfway between two rows of cloth vertices: the vertices stay more than
// the thickness from it, while the ridge comes up through the triangles
// between them. Returns the cloth edges that pass through the ridge's
// triangles at the end (0 when the cloth went over it), and the most cloth
// vertices inside it at any frame. `positions`, when given, gets the cloth.
struct ThreadingResult {
  int cloth_edges_through_body = 0;
  int max_inside = 0;
};
inline TriMesh make_ridge(float top) {
  const float half_length = 0.3f, half_width = 0.03f, height = 0.06f, z0 = 0.02f;
  TriMesh m;
  for (float x : {-half_length, half_length}) {
    m.vertices.push_back({x, top, z0});
    m.vertices.push_back({x, top - height, z0 - half_width});
    m.vertices.push_back({x, top - height, z0 + half_width});
  }
  m.triangles = {{0, 1, 2}, {3, 5, 4}, {0, 3, 4}, {0, 4, 1}, {1, 4, 5}, {1, 5, 2}, {2, 5, 3}, {2, 3, 0}};
  // Outward: away from the prism's centre.
  Vec3 centre{0.f, 0.f, 0.f};
  for (const Vec3& v : m.vertices) centre += v * (1.f / 6.f);
  for (Tri& t : m.triangles) {
    const Vec3 a = m.vertices[t.a], b = m.vertices[t.b], c = m.vertices[t.c];
    if (dot(cross(b - a, c - a), (a + b + c) * (1.f / 3.f) - centre) < 0.f) std::swap(t.b, t.c);
  }
  return m;
}
template <class Sim>
ThreadingResult ridge_through_cloth(const SimParams& base, MatrixX3f* positions = nullptr) {
  const TriMesh cloth = make_grid(10, 10, 0.4f, 0.4f, 0.f);
  SimParams p = base;
  p.gravity = Vec3{0.f, 0.f, 0.f};
  const float start = -0.01f, rise = 0.005f;
  const int frames = 7;
  Sim sim(garment_of(cloth), body_of(make_ridge(start)), p);
  ThreadingResult r;
  for (int f = 1; f <= frames; ++f) {
    sim.step(to_matrix(make_ridge(start + rise * f).vertices));
    r.max_inside = std::max(r.max_inside, sim.measure().inside);
  }
  const MatrixX3f x = sim.positions();
  const TriMesh ridge = make_ridge(start + rise * frames);
  auto at = [&](int v) { return Vec3{x(v, 0), x(v, 1), x(v, 2)}; };
  for (const Tri& t : cloth.triangles)
    for (const auto& e : {std::pair<int, int>{t.a, t.b}, {t.b, t.c}, {t.c, t.a}})
      for (const Tri& b : ridge.triangles)
        if (mesh_detail::segment_crosses(at(e.first), at(e.second), ridge.vertices[b.a], ridge.vertices[b.b],
                                         ridge.vertices[b.c]))
          ++r.cloth_edges_through_body;
  if (positions) *positions = x;
  return r;
}

// The same input twice gives bitwise-identical output.
template <class Sim>
void determinism(const SimParams& p = SimParams{}) {
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 32, 16);
  const TriMesh cloth = make_grid(30, 30, 1.0f, 1.0f, 0.32f);
  auto run = [&] {
    Sim sim(garment_of(cloth), body_of(sphere), p);
    for (int f = 0; f < 8; ++f) sim.step(moved(sphere, {0.f, 0.004f * f, 0.f}));
    return sim.positions();
  };
  const MatrixX3f a = run(), b = run();
  REQUIRE(a.rows() == b.rows());
  REQUIRE(std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0);
}

// A frame's stage times: each is positive and within the frame's total.
// Run in order (the CPU: `sequential`), the four stages are disjoint parts
// of the frame, so they add up to no more than its total; a stage timed
// from the wrong point (the S-BVH from the frame's start, over the D-BVH)
// breaks that. On a GPU the D-BVH branch runs beside the S-BVH's.
template <class Sim>
void stage_times(bool sequential) {
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 32, 16);
  const TriMesh cloth = make_grid(30, 30, 1.0f, 1.0f, 0.32f);
  Sim sim(garment_of(cloth), body_of(sphere), SimParams{});
  for (int f = 1; f <= 12; ++f) {  // refits, and rebuilds: the D-BVH's at frames 1 and 11, the S-BVH's at 10
    sim.step(moved(sphere, {0.f, 0.004f * f, 0.f}));
    const FrameStats s = sim.stats();
    INFO("frame " << f << ": D-BVH " << s.dbvh_ms << ", feature points " << s.feature_points_ms << ", S-BVH "
                  << s.sbvh_ms << ", iterations " << s.iterations_ms << ", total " << s.total_ms << " ms");
    for (double stage : {s.dbvh_ms, s.feature_points_ms, s.sbvh_ms, s.iterations_ms}) {
      REQUIRE(stage > 0.0);
      REQUIRE(stage <= s.total_ms);
    }
    if (sequential) REQUIRE(s.dbvh_ms + s.feature_points_ms + s.sbvh_ms + s.iterations_ms <= s.total_ms * (1 + 1e-9));
  }
}

template <class Sim>
void bad_input() {
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 16, 8);
  const TriMesh cloth = make_grid(6, 6, 1.0f, 1.0f, 0.4f);
  SimParams p;
  Sim sim(garment_of(cloth), body_of(sphere), p);
  // A body whose vertex count changes.
  MatrixX3f fewer = body_of(sphere).rest_vertices.topRows(10);
  REQUIRE_THROWS_WITH(sim.step(fewer), Catch::Contains("vertices, expected"));
  // NaN in the body.
  MatrixX3f nan_body = body_of(sphere).rest_vertices;
  nan_body(3, 1) = std::nanf("");
  REQUIRE_THROWS_WITH(sim.step(nan_body), Catch::Contains("body vertex 3 is NaN"));
  // An empty garment.
  REQUIRE_THROWS_AS(Sim(Garment{}, body_of(sphere), p), InputError);
  // Out-of-range triangle indices.
  Garment broken = garment_of(cloth);
  broken.triangles(2, 1) = 999;
  REQUIRE_THROWS_WITH(Sim(broken, body_of(sphere), p), Catch::Contains("triangle 2 has index 999 out of range"));
  // Bad parameters.
  SimParams bad = p;
  bad.frame_dt = 0.f;
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("frame_dt"));
  bad = p;
  bad.iterations = 0;
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("iterations"));
  bad.iterations = 1000000;
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("iterations must be in [1, 10000]"));
  bad = p;
  bad.thickness = -1.f;
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("thickness"));
  for (float relaxation : {-1.f, 2.f, std::nanf("")}) {
    bad = p;
    bad.relaxation = relaxation;
    REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("relaxation must be in (0, 2)"));
  }
  bad = p;
  bad.solver = static_cast<Solver>(7);
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), body_of(sphere), bad), Catch::Contains("unknown solver"));
  // A garment that starts inside the body: an error, unless asked to resolve.
  const TriMesh inside = make_grid(6, 6, 0.2f, 0.2f, 0.0f);
  REQUIRE_THROWS_WITH(Sim(garment_of(inside), body_of(sphere), p), Catch::Contains("start inside the body"));
  SimParams resolve = p;
  resolve.resolve_initial_penetration = true;
  Sim fixed(garment_of(inside), body_of(sphere), resolve);
  REQUIRE(fixed.measure().inside == 0);
}

// A skinned box: the lower half follows joint 0 (still), the upper half joint
// 1, a band in between both. Joint 1 lifts and turns the top frame by frame;
// the backend's skinning matches skin_on_host, and a cloth bound to the top
// follows it.
inline Skin box_skin(const TriMesh& box) {
  Skin s;
  s.bind_vertices = box.vertices;
  s.num_joints = 2;
  for (const Vec3& v : box.vertices) {
    const float w1 = v.y > 0.05f ? 1.f : (v.y < -0.05f ? 0.f : 0.5f);
    s.influences.push_back({{0, 1, 0, 0}, {1.f - w1, w1, 0.f, 0.f}});
  }
  return s;
}
// A box of the given resolution with box_skin.
inline Body skinned_box(int resolution) {
  const TriMesh box = make_box({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}, resolution);
  Body body = body_of(box);
  body.skin = box_skin(box);
  return body;
}
inline std::vector<JointTransform> box_pose(int frame) {
  const float a = 0.02f * frame, c = std::cos(a), sn = std::sin(a);
  JointTransform lift{{c, 0, sn, 0, 0, 1, 0, 0.005f * frame, -sn, 0, c, 0}};  // turn about y, then lift
  return {JointTransform::identity(), lift};
}

template <class Sim>
void skinned_body() {
  const TriMesh box = make_box({-0.2f, -0.2f, -0.2f}, {0.2f, 0.2f, 0.2f}, 8);
  const TriMesh cloth = make_grid(12, 12, 0.3f, 0.3f, 0.21f);
  Body body = body_of(box);
  body.skin = box_skin(box);
  Garment g = garment_of(cloth);
  Sim sim(g, body, SimParams{});
  for (int f = 1; f <= 8; ++f) {
    sim.step_skinned(box_pose(f));
    const std::vector<Vec3> expect = skin_on_host(body.skin, box_pose(f));
    const MatrixX3f got = sim.body_positions();
    double err = 0;
    for (int i = 0; i < got.rows(); ++i)
      err = std::max(err, static_cast<double>(length(Vec3{got(i, 0), got(i, 1), got(i, 2)} - expect[i])));
    REQUIRE(err <= 1e-6);
  }
  const QualityMetrics q = sim.measure();
  REQUIRE(q.finite);
  REQUIRE(q.inside == 0);  // the cloth rode up with the rising, turning top
  REQUIRE(sim.positions().col(1).minCoeff() > 0.2f + 0.005f * 8 - 0.01f);
  // Bad input: wrong joint count, NaN transform, no skin.
  REQUIRE_THROWS_WITH(sim.step_skinned({JointTransform::identity()}),
                      Catch::Contains("1 joint transforms for a skin of 2 joints"));
  std::vector<JointTransform> bad = box_pose(1);
  bad[1].m[3] = NAN;
  REQUIRE_THROWS_WITH(sim.step_skinned(bad), Catch::Contains("joint transform 1 is NaN or Inf"));
  Sim plain(garment_of(cloth), body_of(box), SimParams{});
  REQUIRE_THROWS_WITH(plain.step_skinned(box_pose(1)), Catch::Contains("without a skin"));
  Body wrong = body;
  wrong.skin.influences[3].weight[0] = 0.7f;  // sums to 1.7 or 1.2
  REQUIRE_THROWS_WITH(Sim(garment_of(cloth), wrong, SimParams{}), Catch::Contains("the weights of vertex 3 sum to"));
}

// Pair k of a batch: a cloth of its own size lying on a sphere of its own
// size, which rises into it fast enough to make feature points, and sways;
// pins on one edge of every other pair. Rebuild intervals of 2 and 3 frames
// give every kind of frame (which trees it rebuilds) within 20 frames.
struct BatchPair {
  Garment garment;
  Body body;
  TriMesh sphere;
  MatrixX3f pose(int frame) const {
    return moved(sphere, {0.01f * std::sin(0.7f * frame), 0.012f * frame, 0.f});
  }
};
inline BatchPair batch_pair(int k) {
  BatchPair p;
  const float r = 0.25f + 0.02f * static_cast<float>(k % 5);
  p.sphere = make_sphere({0.f, 0.f, 0.f}, r, 24 + 4 * (k % 3), 12 + 2 * (k % 3));
  const int n = 20 + 6 * (k % 4);
  const TriMesh cloth = make_grid(n, n, 0.9f, 0.9f, r + 0.006f);
  p.garment = garment_of(cloth);
  if (k % 2 == 1)
    for (int i = 0; i < n; ++i) p.garment.pinned.push_back(i);
  p.body = body_of(p.sphere);
  return p;
}
struct BatchScenes {
  std::vector<BatchPair> pairs;
  std::vector<Garment> garments;
  std::vector<Body> bodies;
};
inline BatchScenes batch_scenes(int pairs) {
  BatchScenes b;
  for (int k = 0; k < pairs; ++k) {
    b.pairs.push_back(batch_pair(k));
    b.garments.push_back(b.pairs.back().garment);
    b.bodies.push_back(b.pairs.back().body);
  }
  return b;
}
inline SimParams batch_params() {
  SimParams p;
  p.dbvh_rebuild_interval = 2;
  p.sbvh_rebuild_interval = 3;
  return p;
}

}  // namespace scenarios
