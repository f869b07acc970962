#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <set>

#include "scenarios.hpp"
#include "tryon/attach.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/batch.hpp"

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
TEST_CASE("cpu: long-range attachments reduce the stretch of a hanging cloth", "[sim]") {
  scenarios::long_range_attachments<CpuVerlet>();
}
TEST_CASE("cpu: tethers reach each vertex's nearest fixed vertex along the fabric", "[sim]") {
  // A 1 m strip of 10 edges, fixed at vertex 0 and vertex 10: vertex 3 hangs
  // from vertex 0 at 0.3 m, vertex 8 from vertex 10 at 0.2 m.
  std::vector<Vec3> rest;
  std::vector<Tri> tris;
  for (int i = 0; i <= 10; ++i) {
    rest.push_back({0.1f * i, 0.f, 0.f});
    rest.push_back({0.1f * i, 0.f, 0.05f});
  }
  for (int i = 0; i < 10; ++i) {
    tris.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    tris.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  std::vector<char> fixed(rest.size(), 0);
  fixed[0] = fixed[20] = 1;
  const std::vector<Tether> t = build_tethers(rest, tris, {}, fixed);
  REQUIRE(t[0].anchor == -1);
  REQUIRE(t[6].anchor == 0);
  REQUIRE(t[6].rest == Approx(0.3f));
  REQUIRE(t[16].anchor == 20);
  REQUIRE(t[16].rest == Approx(0.2f));
  REQUIRE(t[7].rest >= length(rest[7] - rest[0]));  // never shorter than the straight line
}
TEST_CASE("cpu: bind_to_body reproduces the vertex at the rest pose", "[sim]") {
  using namespace scenarios;
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 24, 12);
  const TriMesh cloth = make_grid(10, 10, 0.4f, 0.4f, 0.302f);
  const Garment g = garment_of(cloth);
  const Body b = body_of(sphere);
  const std::vector<int> near = vertices_near_body(g.positions, b, 0.005f);
  REQUIRE(!near.empty());
  REQUIRE(near.size() < cloth.vertices.size());
  for (const Attachment& a : bind_to_body(g.positions, near, b)) {
    const Tri t = sphere.triangles[a.triangle];
    const Vec3 A = sphere.vertices[t.a], B = sphere.vertices[t.b], C = sphere.vertices[t.c];
    const Vec3 p = A * a.u + B * a.v + C * a.w + triangle_normal(A, B, C) * a.offset;
    REQUIRE(length(p - cloth.vertices[a.vertex]) < 1e-5f);
  }
}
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
TEST_CASE("cpu: attached vertices in a crease end outside the body", "[sim]") {
  scenarios::attached_crease<CpuVerlet>();
  scenarios::attached_crease<CpuVerlet>(scenarios::jacobi_params());
}

TEST_CASE("cpu: attached vertices that a limb passes through end outside it", "[sim]") {
  scenarios::attached_limb<CpuVerlet>();
  scenarios::attached_limb<CpuVerlet>(scenarios::jacobi_params());
}
TEST_CASE("cpu: face collisions stop a ridge threading the cloth", "[sim]") {
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << (solver == Solver::jacobi ? "jacobi" : "gauss_seidel"));
  SimParams p = scenarios::with_solver(SimParams{}, solver);
  // Without them the ridge comes up between the vertices: the scene shows
  // the case (each cloth edge over the ridge crosses two of its faces).
  const scenarios::ThreadingResult off = scenarios::ridge_through_cloth<CpuVerlet>(p);
  CHECK(off.max_inside == 0);
  CHECK(off.cloth_edges_through_body > 0);
  p.face_collisions = true;
  const scenarios::ThreadingResult on = scenarios::ridge_through_cloth<CpuVerlet>(p);
  CHECK(on.max_inside == 0);
  // Gauss-Seidel takes the cloth over the ridge; Jacobi's averaged steps
  // left 2 of the 80 edges through it when this was written.
  if (solver == Solver::gauss_seidel)
    CHECK(on.cloth_edges_through_body == 0);
  else
    CHECK(on.cloth_edges_through_body * 10 <= off.cloth_edges_through_body);
  p.frame_path = FramePath::fused;
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains("face_collisions runs on the multi-kernel path only"));
}
TEST_CASE("cpu: two runs are bitwise equal", "[sim]") { scenarios::determinism<CpuVerlet>(); }
TEST_CASE("cpu: bad input gives clear errors", "[sim]") { scenarios::bad_input<CpuVerlet>(); }
TEST_CASE("cpu: stage times lie within the frame", "[sim]") { scenarios::stage_times<CpuVerlet>(true); }
TEST_CASE("cpu: a skinned body is posed on the backend", "[sim]") { scenarios::skinned_body<CpuVerlet>(); }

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

// A fan of 100 triangles around one vertex: its 100 spokes must take 100
// colours, more than one word of the colouring's bits a vertex holds.
TEST_CASE("cpu: a vertex with more than 64 constraints gets one colour for each", "[sim]") {
  std::vector<Vec3> v{{0.f, 0.f, 0.f}};
  std::vector<Tri> t;
  for (int i = 0; i < 100; ++i) v.push_back({std::cos(0.0628f * i), std::sin(0.0628f * i), 0.f});
  for (int i = 0; i < 100; ++i) t.push_back({0, 1 + i, 1 + (i + 1) % 100});
  const ClothTopology topo = build_cloth_topology(v, t, {}, 1.f, {});
  REQUIRE(topo.colour_offsets.size() == 101);  // the greedy colouring's lower bound: the centre's 100 spokes
  for (std::size_t c = 0; c + 1 < topo.colour_offsets.size(); ++c) {
    std::vector<int> used(v.size(), 0);
    for (int k = topo.colour_offsets[c]; k < topo.colour_offsets[c + 1]; ++k)
      for (int u : topo.constraints[static_cast<std::size_t>(k)].v)
        if (u >= 0) REQUIRE(used[static_cast<std::size_t>(u)]++ == 0);
  }
  REQUIRE(topo.colour_offsets.back() == static_cast<int>(topo.constraints.size()));
}

TEST_CASE("cpu: constraints from the topology - stretch shear bend seam", "[sim]") {
  // A 2 x 1 quad strip, each quad split along a diagonal: 7 quad sides
  // (stretch) and 2 diagonals (shear); 3 interior edges give 3 bends.
  const TriMesh m = make_grid(2, 1, 2.f, 1.f, 0.f);
  const ClothTopology t = build_cloth_topology(m.vertices, m.triangles, {{0, 4, 5, 0.5f}}, 1.f, {});
  REQUIRE(t.count(kStretch) == 7);
  REQUIRE(t.count(kShear) == 2);
  REQUIRE(t.count(kBend) == 3);
  REQUIRE(t.count(kSeam) == 1);
  // Masses: a third of the adjacent triangles' area, density 1; 2 m^2 in all.
  double total = 0;
  for (float w : t.inv_mass) total += 1.0 / w;
  REQUIRE(total == Approx(2.0));
  // Colours: no two constraints of a colour share a vertex.
  for (std::size_t c = 0; c + 1 < t.colour_offsets.size(); ++c) {
    std::vector<int> used(m.vertices.size(), 0);
    for (int k = t.colour_offsets[c]; k < t.colour_offsets[c + 1]; ++k)
      for (int v : t.constraints[k].v)
        if (v >= 0) REQUIRE(used[v]++ == 0);
  }
  REQUIRE(t.colour_offsets.back() == static_cast<int>(t.constraints.size()));

  // The solvers' packed form: the 12 one-vertex-an-end constraints as pairs,
  // the stitch as a general one, in the same order.
  const PackedConstraints packed = pack_constraints(t.constraints);
  REQUIRE(packed.packed.size() == t.constraints.size());
  REQUIRE(packed.general.size() == 1);
  for (std::size_t c = 0; c < t.constraints.size(); ++c) {
    const DistanceConstraint& k = t.constraints[c];
    const PackedConstraint& p = packed.packed[c];
    REQUIRE(p.type == k.type);
    REQUIRE(p.rest == k.rest);
    if (k.type == kSeam) {
      REQUIRE_FALSE(p.is_pair());
      REQUIRE(packed.general[p.general_index()].v[3] == k.v[3]);
    } else {
      REQUIRE(p.is_pair());
      REQUIRE(p.a == k.v[0]);
      REQUIRE(p.b == k.v[2]);
    }
  }
  // Gauss-Seidel's weights beside each record: a pair's inverse masses
  // (none for the stitch, whose masses are read at its slots), its type's
  // stiffness and compliance.
  const std::vector<float> stiffness{0.9f, 0.1f, 1.f, 0.7f}, compliance{1e-7f, 1e-5f, 0.f, 1e-6f};
  const std::vector<ColourWeights> weights = colour_weights(packed.packed, t.inv_mass, stiffness, compliance);
  REQUIRE(weights.size() == packed.packed.size());
  for (std::size_t c = 0; c < weights.size(); ++c) {
    const PackedConstraint& p = packed.packed[c];
    REQUIRE(weights[c].stiffness == stiffness[p.type]);
    REQUIRE(weights[c].compliance == compliance[p.type]);
    REQUIRE(weights[c].wa == (p.is_pair() ? t.inv_mass[p.a] : 0.f));
    REQUIRE(weights[c].wb == (p.is_pair() ? t.inv_mass[p.b] : 0.f));
  }
}

// A batch of N pairs gives bitwise the same frames as N single runs. Pairs
// 4 and 5 wear pair 0's and pair 1's grids (at other heights: the same
// tables), and pairs 3 to 5 stand on spheres meshed as pairs 0 to 2's, so
// they run on the tables those pairs' simulators made.
TEST_CASE("cpu: a batch equals single runs", "[sim][batch]") {
  using namespace scenarios;
  const int pairs = 6, frames = 20;
  const BatchScenes b = batch_scenes(pairs);
  const std::vector<BatchPair>& scenes = b.pairs;
  const std::vector<Garment>& garments = b.garments;
  const std::vector<Body>& bodies = b.bodies;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  const bool face_collisions = GENERATE(false, true);
  INFO("solver " << solver_name(solver) << ", face collisions " << face_collisions);
  SimParams p = with_solver(batch_params(), solver);
  p.face_collisions = face_collisions;
  BatchSimulator<CpuBackend, Verlet, Lbvh> batch(garments, bodies, p);
  REQUIRE(batch.size() == pairs);
  REQUIRE(batch.garment_tables() == 4);
  REQUIRE(batch.body_tables() == 3);
  REQUIRE_FALSE(batch.fused());  // no fused path on the CPU
  // The fused kernel's tuning is checked on every backend; without a fused
  // path it stays at one block.
  REQUIRE_THROWS_WITH(batch.set_blocks_per_sm(3), Catch::Contains("0, 1 or 2, not 3"));
  REQUIRE_THROWS_WITH(batch.set_blocks_per_sm(-1), Catch::Contains("0, 1 or 2, not -1"));
  REQUIRE(batch.set_blocks_per_sm(2) == 1);
  std::vector<std::unique_ptr<CpuVerlet>> singles;
  for (int k = 0; k < pairs; ++k) singles.emplace_back(new CpuVerlet(garments[k], bodies[k], p));
  REQUIRE(batch.counts().size() == static_cast<std::size_t>(pairs));
  for (const FrameCounts& c : batch.counts()) REQUIRE((c.feature_points == 0 && c.contacts == 0));
  int feature_points = 0, contacts = 0;
  for (int f = 1; f <= frames; ++f) {
    std::vector<MatrixX3f> poses;
    for (int k = 0; k < pairs; ++k) poses.push_back(scenes[k].pose(f));
    batch.step(poses);
    const std::vector<FrameCounts> counts = batch.counts();  // before any pair's stats()
    for (int k = 0; k < pairs; ++k) {
      INFO("frame " << f << " pair " << k);
      singles[k]->step(poses[k]);
      REQUIRE(batch[k].feature_point_triangles() == singles[k]->feature_point_triangles());
      REQUIRE(counts[k].feature_points == scenarios::count_marked(batch[k].feature_point_triangles()));
      REQUIRE(counts[k].contacts == scenarios::count_marked(batch[k].contact_triangles()));
      REQUIRE(batch[k].stats().feature_points == counts[k].feature_points);
      REQUIRE(batch[k].stats().contacts == counts[k].contacts);
      feature_points += counts[k].feature_points;
      contacts += counts[k].contacts;
    }
  }
  REQUIRE(feature_points > 0);
  REQUIRE(contacts > 0);
  // A pair stepped on its own is counted as it is now.
  batch[2].step(scenes[2].pose(frames + 1));
  singles[2]->step(scenes[2].pose(frames + 1));
  REQUIRE(batch.counts()[2].contacts == scenarios::count_marked(singles[2]->contact_triangles()));
  REQUIRE(batch.counts()[2].feature_points == scenarios::count_marked(singles[2]->feature_point_triangles()));
  REQUIRE_THROWS_WITH(batch.set_blocks_per_sm(1), Catch::Contains("before the first step"));
  for (int k = 0; k < pairs; ++k) {
    const MatrixX3f a = batch[k].positions(), b = singles[k]->positions();
    REQUIRE(std::memcmp(a.data(), b.data(), sizeof(float) * a.size()) == 0);
  }
}

// The counts' offsets are ints: a batch whose vertices overflow them is an
// error, not a wrapped offset.
TEST_CASE("cpu: the counts refuse more than 2^31 - 1 vertices in all", "[sim][batch]") {
  CpuBackend backend;
  sim_detail::MarkCounter<CpuBackend> counter;
  const std::vector<GarmentMarks> marks(2, GarmentMarks{nullptr, nullptr});
  REQUIRE_THROWS_WITH(counter.set(backend, marks, {std::numeric_limits<int>::max(), 1}),
                      Catch::Contains("more than 2^31 - 1 vertices"));
  REQUIRE_NOTHROW(counter.set(backend, marks, {std::numeric_limits<int>::max() - 1, 1}));
}

// Pairs share a garment's (a body's) tables only where every table is the
// same: a pin more or another grid (another mesh) makes tables of their own.
TEST_CASE("cpu: a batch shares equal garment and body tables only", "[sim][batch]") {
  using namespace scenarios;
  using Batch = BatchSimulator<CpuBackend, Verlet, Lbvh>;
  const BatchPair a = batch_pair(0), b = batch_pair(2);
  REQUIRE(Batch({a.garment, a.garment, a.garment}, {a.body, a.body, a.body}, SimParams{}).garment_tables() == 1);
  const Batch two({a.garment, b.garment, a.garment}, {a.body, b.body, a.body}, SimParams{});
  REQUIRE(two.garment_tables() == 2);
  REQUIRE(two.body_tables() == 2);
  // An equal garment is built once: its pairs share one topology.
  REQUIRE(&two[0].topology() == &two[2].topology());
  REQUIRE(&two[0].topology() != &two[1].topology());
  // An equal garment is still checked against each pair's body: an
  // attachment to a triangle that only the first pair's body has.
  Garment attached = a.garment;
  attached.attachments.push_back(Attachment{0, static_cast<int>(a.body.triangles.rows()), 1.f, 0.f, 0.f, 0.f});
  REQUIRE(b.body.triangles.rows() > a.body.triangles.rows());
  SimParams pushed_out;  // the larger sphere takes in a's grid at the start
  pushed_out.resolve_initial_penetration = true;
  REQUIRE_NOTHROW(Batch({attached}, {b.body}, pushed_out));
  REQUIRE_THROWS_WITH(Batch({attached, attached}, {b.body, a.body}, pushed_out),
                      Catch::Contains("pair 1") && Catch::Contains("out of range"));
  // Another start shape over the same rest shape: another garment, but the
  // same tables.
  Garment moved = a.garment;
  moved.rest_positions = a.garment.positions;
  moved.positions.col(2).array() += 0.001f;
  const Batch same_tables({a.garment, moved}, {a.body, a.body}, SimParams{});
  REQUIRE(same_tables.garment_tables() == 1);
  REQUIRE(&same_tables[0].topology() != &same_tables[1].topology());
  Garment pinned = a.garment;
  pinned.pinned.push_back(0);
  REQUIRE(Batch({a.garment, pinned}, {a.body, a.body}, SimParams{}).garment_tables() == 2);
  // One material for the whole batch, but another batch's material gives
  // other stiffness tables: the pairs of one batch still share theirs.
  SimParams stiff;
  stiff.material.stretch_stiffness = 0.5f;
  REQUIRE(Batch({a.garment, a.garment}, {a.body, a.body}, stiff).garment_tables() == 1);
  // Shared tables give each pair the frames it gets alone.
  Batch batch({a.garment, pinned, a.garment}, {a.body, a.body, a.body}, SimParams{});
  CpuVerlet alone(a.garment, a.body, SimParams{}), alone_pinned(pinned, a.body, SimParams{});
  for (int f = 1; f <= 5; ++f) {
    batch.step({a.pose(f), a.pose(f), a.pose(f)});
    alone.step(a.pose(f));
    alone_pinned.step(a.pose(f));
  }
  const MatrixX3f x0 = batch[0].positions(), x1 = batch[1].positions(), x2 = batch[2].positions();
  const MatrixX3f y = alone.positions(), y_pinned = alone_pinned.positions();
  REQUIRE(std::memcmp(x0.data(), y.data(), sizeof(float) * y.size()) == 0);
  REQUIRE(std::memcmp(x2.data(), y.data(), sizeof(float) * y.size()) == 0);
  REQUIRE(std::memcmp(x1.data(), y_pinned.data(), sizeof(float) * y.size()) == 0);
  REQUIRE(std::memcmp(x1.data(), y.data(), sizeof(float) * y.size()) != 0);  // the pin matters

  // Skinned bodies of one model share its skin; each pair moves its own way.
  const Body box = skinned_box(8);
  const Garment small = garment_of(make_grid(12, 12, 0.3f, 0.3f, 0.21f)),
                large = garment_of(make_grid(16, 16, 0.3f, 0.3f, 0.21f));
  Batch skinned({small, large, small}, {box, box, box}, batch_params());
  REQUIRE(skinned.garment_tables() == 2);
  REQUIRE(skinned.body_tables() == 1);
  std::vector<std::unique_ptr<CpuVerlet>> singles;
  for (const Garment* g : {&small, &large, &small}) singles.emplace_back(new CpuVerlet(*g, box, batch_params()));
  for (int f = 1; f <= 6; ++f) {
    const std::vector<std::vector<JointTransform>> joints{box_pose(f), box_pose(2 * f), box_pose(3 * f)};
    skinned.step_skinned(joints);
    for (int k = 0; k < 3; ++k) singles[static_cast<std::size_t>(k)]->step_skinned(joints[static_cast<std::size_t>(k)]);
  }
  for (int k = 0; k < 3; ++k) {
    const MatrixX3f p = skinned[k].positions(), q = singles[static_cast<std::size_t>(k)]->positions();
    REQUIRE(std::memcmp(p.data(), q.data(), sizeof(float) * q.size()) == 0);
  }
  const MatrixX3f p0 = skinned[0].positions(), p2 = skinned[2].positions();
  REQUIRE(std::memcmp(p0.data(), p2.data(), sizeof(float) * p0.size()) != 0);  // other poses
}

TEST_CASE("cpu: batch input errors", "[sim][batch]") {
  using namespace scenarios;
  const BatchPair a = batch_pair(0), b = batch_pair(1);
  using Batch = BatchSimulator<CpuBackend, Verlet, Lbvh>;
  REQUIRE_THROWS_WITH(Batch({a.garment, b.garment}, {a.body}, SimParams{}), Catch::Contains("2 garments for 1 bodies"));
  REQUIRE_THROWS_WITH(Batch({}, {}, SimParams{}), Catch::Contains("empty batch"));
  SimParams fused;
  fused.frame_path = FramePath::fused;
  REQUIRE_THROWS_WITH(Batch({a.garment}, {a.body}, fused), Catch::Contains("pair 0") && Catch::Contains("needs a GPU backend"));
  Garment broken = b.garment;
  broken.triangles(0, 0) = 1 << 20;
  REQUIRE_THROWS_WITH(Batch({a.garment, broken}, {a.body, b.body}, SimParams{}), Catch::Contains("pair 1"));
  Batch batch({a.garment, b.garment}, {a.body, b.body}, SimParams{});
  REQUIRE_THROWS_WITH(batch.step({a.pose(1)}), Catch::Contains("1 poses for 2 pairs"));
  REQUIRE_THROWS_WITH(batch.step({a.pose(1), a.pose(1)}),
                      Catch::Contains("pair 1: BatchSimulator::step") && Catch::Contains("vertices, expected"));
  REQUIRE(batch.frame() == 0);  // checked before any pair stepped
  REQUIRE(batch[0].frame() == 0);
}

TEST_CASE("cpu: the fused frame path is an error on the CPU", "[sim]") {
  using namespace scenarios;
  const BatchPair a = batch_pair(0);
  SimParams p;
  p.frame_path = FramePath::fused;
  REQUIRE_THROWS_WITH(CpuVerlet(a.garment, a.body, p), Catch::Contains("needs a GPU backend"));
  p.frame_path = FramePath::multi_kernel;
  CpuVerlet sim(a.garment, a.body, p);
  REQUIRE(sim.frame_path() == FramePath::multi_kernel);
  REQUIRE(frame_path_by_name("fused") == FramePath::fused);
  REQUIRE_THROWS_WITH(frame_path_by_name("fast"), Catch::Contains("unknown frame path"));
}

// The Jacobi solver: a substep in one pass per vertex. Free fall (both
// parities of the buffer pairs), pins, settling, determinism and the drape
// hold as for Gauss-Seidel; it is a different solver, and a softer one per
// iteration (docs/solvers.md has the measurements).
TEST_CASE("cpu: the Jacobi solver", "[sim][jacobi]") {
  using namespace scenarios;
  SimParams p = jacobi_params();
  REQUIRE(p.relaxation_in_effect() == kJacobiRelaxation);
  REQUIRE(SimParams{}.relaxation_in_effect() == 1.f);
  REQUIRE(solver_by_name("jacobi") == Solver::jacobi);
  REQUIRE_THROWS_WITH(solver_by_name("newton"), Catch::Contains("unknown solver 'newton'"));
  SECTION("free fall, several substep counts") {
    for (int iterations : {25, 24, 1}) {
      INFO(iterations << " iterations");
      p.iterations = iterations;
      free_fall<CpuVerlet>(p);
      free_fall<CpuXpbd>(p);
    }
  }
  SECTION("hanging cloth") { hanging_cloth<CpuVerlet>(p); }
  SECTION("bitwise determinism") { determinism<CpuVerlet>(p); }
  SECTION("drape on a sphere") {
    const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 48, 24);
    const TriMesh cloth = make_grid(40, 40, 1.0f, 1.0f, 0.35f);
    auto drape = [&](Solver s) {
      CpuVerlet sim(garment_of(cloth), body_of(sphere), with_solver(SimParams{}, s));
      for (int f = 0; f < 60; ++f) sim.step(body_of(sphere).rest_vertices);
      REQUIRE(sim.stats().contacts > 100);
      return std::make_pair(sim.measure(), sim.positions());
    };
    const auto [jq, jx] = drape(Solver::jacobi);
    const auto [gq, gx] = drape(Solver::gauss_seidel);
    INFO("mean strain: Jacobi " << jq.mean_strain << ", Gauss-Seidel " << gq.mean_strain);
    REQUIRE(jq.finite);
    REQUIRE(jq.inside == 0);
    REQUIRE(jq.mean_strain < 0.05);
    REQUIRE(jq.max_strain < 0.25);
    // Not the Gauss-Seidel result under another name: softer, and elsewhere.
    REQUIRE(jq.mean_strain > gq.mean_strain);
    REQUIRE((jx - gx).cwiseAbs().maxCoeff() > 1e-3);
  }
}

// A Jacobi substep leaves the next substep's predictions (JacobiPrediction)
// exactly as Integrate::predicted makes them from the positions it wrote (the
// first pass reads those records instead of the positions), and the order in
// which the first pass takes the constraints changes no bit (the gather sums
// in the topology's order). A chain of three vertices (the first pinned) and
// a stitch-like general constraint, stepped by hand with the per-element
// functions.
TEST_CASE("cpu: Jacobi substeps: the next predictions, and any pass order gives the same bits", "[sim][jacobi]") {
  const std::vector<DistanceConstraint> constraints = {
      {{0, -1, 1, -1}, {1.f, 0.f, 1.f, 0.f}, 1.f, kStretch},
      {{1, -1, 2, -1}, {1.f, 0.f, 1.f, 0.f}, 1.f, kStretch},
      {{3, -1, 1, 2}, {1.f, 0.f, 0.5f, 0.5f}, 0.f, kSeam}};  // vertex 3 to the middle of (1, 2)
  // The pass order that the simulator uses: by lowest vertex, ties in order.
  REQUIRE(jacobi_pass_order(constraints) == std::vector<int>{0, 1, 2});
  // Reversed: the one on vertex 0 first, then the two whose lowest vertex is 1, in their order.
  REQUIRE(jacobi_pass_order({constraints[2], constraints[1], constraints[0]}) == std::vector<int>{2, 0, 1});

  // Three substeps with the first pass over the constraints in `order`; the positions after.
  auto run = [&](const std::vector<int>& order) {
    std::vector<Vec3> x = {{0.f, 0.f, 0.f}, {1.2f, 0.1f, 0.f}, {2.5f, -0.2f, 0.1f}, {1.1f, 0.5f, 0.f}};
    std::vector<Vec3> x_prev = {{0.f, 0.f, 0.f}, {1.1f, 0.1f, 0.f}, {2.6f, -0.1f, 0.1f}, {1.1f, 0.4f, 0.f}};
    const std::vector<float> inv_mass = {0.f, 1.f, 2.f, 1.f};
    const std::vector<Vec3> fixed_target = {{0.f, 0.1f, 0.f}, {}, {}, {}};  // the pin's place this frame
    const JacobiTables tables = build_jacobi_tables(constraints, 4, order);
    const PackedConstraints& packed = tables.pass;
    const VertexConstraints& vc = tables.vertices;
    REQUIRE(packed.general.size() == 1);
    REQUIRE(vc.offsets == std::vector<int>{0, 1, 4, 6, 7});
    // Vertex 1: an end of the stitch (weight 0.5), whose step is where the order puts constraint 2.
    const int stitch_slot = static_cast<int>(std::find(order.begin(), order.end(), 2) - order.begin());
    REQUIRE(vc.constraints[3].constraint == stitch_slot);
    REQUIRE(vc.constraints[3].factor == -0.5f);
    const std::vector<float> stiffness(kConstraintTypes, 1.f), compliance(kConstraintTypes, 0.f);
    std::vector<int> candidate(4, -1), contact(4, -1);
    const std::vector<Attachment> attach(4, Attachment{-1, -1, 0.f, 0.f, 0.f, 0.f});
    std::vector<JacobiPrediction> predicted(4);
    std::vector<JacobiStep> steps(constraints.size());
    const Integrate<Verlet> integrate{x.data(), x_prev.data(), inv_mass.data(), fixed_target.data(),
                                      Vec3{0.f, -9.81f, 0.f}, 0.004f, 0.99f};
    // No candidates: no collision.
    const Collide<BruteForceView> collide{inv_mass.data(), attach.data(), BodyView{nullptr, 0}, candidate.data(),
                                          0.01f,           0.f,           0.f,                  contact.data(),
                                          BruteForceView{}};
    const TetherCollide<Verlet, BruteForceView> finish{integrate, nullptr, collide};
    const JacobiSubstep<Verlet, BruteForceView> substep{
        integrate,        packed.packed.data(), packed.general.data(), stiffness.data(), compliance.data(),
        predicted.data(), steps.data(),         vc.offsets.data(),     vc.constraints.data(), 1.f, finish};
    auto require_predictions = [&] {
      for (int i = 0; i < 4; ++i) {
        INFO("vertex " << i);
        REQUIRE(predicted[i].x == integrate.predicted(i));  // bitwise
        REQUIRE(predicted[i].inv_mass == inv_mass[i]);
      }
    };
    for (int i = 0; i < 4; ++i) substep.first_predictions()(i);
    require_predictions();
    for (int s = 0; s < 3; ++s) {
      INFO("substep " << s);
      for (int c = 0; c < 3; ++c) substep.constraint_steps()(c);
      for (int i = 0; i < 4; ++i) substep(i);
      REQUIRE(x[0] == fixed_target[0]);  // the pin sits at its place, with no velocity
      REQUIRE(x_prev[0] == fixed_target[0]);
      require_predictions();
    }
    // The chain was stretched (1.2 and 1.3 m against 1 m): the substeps pulled it in.
    REQUIRE(length(x[1] - x[0]) < 1.15f);
    REQUIRE(length(x[2] - x[1]) < 1.25f);
    return x;
  };
  REQUIRE_THROWS_WITH(build_jacobi_tables(constraints, 4, {0, 1}), Catch::Contains("2 entries for 3 constraints"));
  REQUIRE_THROWS_WITH(build_jacobi_tables(constraints, 4, {0, 2, 2}), Catch::Contains("not a permutation"));
  const std::vector<Vec3> in_topology_order = run({0, 1, 2});
  for (const std::vector<int>& order : {std::vector<int>{2, 0, 1}, std::vector<int>{1, 2, 0}}) {
    const std::vector<Vec3> x = run(order);
    for (int i = 0; i < 4; ++i) REQUIRE(x[i] == in_topology_order[i]);  // bitwise
  }
}

// A sphere of radius 0.3 m at the origin as the collision sees a body: its
// triangle records (corners, neighbours, pseudo-normals) and their boxes.
struct SphereBody {
  TriMesh mesh = make_sphere(Vec3{0.f, 0.f, 0.f}, 0.3f, 24, 16);
  BodyTopology topo = build_body_topology(static_cast<int>(mesh.vertices.size()), mesh.triangles);
  int nt = static_cast<int>(topo.tris.size()), nv = topo.num_vertices;
  std::vector<BodyTriangle> records = std::vector<BodyTriangle>(nt);
  std::vector<Aabb> boxes = std::vector<Aabb>(nt);
  SphereBody() {
    std::vector<Vec3> face_normals(nt), vertex_normals(nv);
    for (int t = 0; t < nt; ++t) FaceNormals{mesh.vertices.data(), topo.tris.data(), face_normals.data()}(t);
    for (int v = 0; v < nv; ++v)
      VertexNormals{mesh.vertices.data(), topo.tris.data(), face_normals.data(), topo.vertex_offsets.data(),
                    topo.vertex_corners.data(), vertex_normals.data()}(v);
    for (int t = 0; t < nt; ++t)
      BodyTriangles{mesh.vertices.data(), topo.tris.data(), face_normals.data(), vertex_normals.data(),
                    topo.edge_neighbor.data(), records.data(), boxes.data()}(t);
  }
  BodyView view() const { return BodyView{records.data(), nt}; }
  BruteForceView bvh() const { return BruteForceView{boxes.data(), nt}; }
  // The triangle whose centroid lies farthest along dir.
  int farthest_along(Vec3 dir) const {
    int best = 0;
    float best_d = -FLT_MAX;
    for (int t = 0; t < nt; ++t) {
      const Tri f = topo.tris[t];
      const float d = dot(mesh.vertices[f.a] + mesh.vertices[f.b] + mesh.vertices[f.c], dir);
      if (d > best_d) {
        best_d = d;
        best = t;
      }
    }
    return best;
  }
  // The triangle nearest to p (the lowest index on a tie).
  int nearest_to(Vec3 p) const {
    int best = 0;
    for (int t = 1; t < nt; ++t)
      if (point_triangle_distance2(view(), t, p) < point_triangle_distance2(view(), best, p)) best = t;
    return best;
  }
};

// The fused kernels' walk (WalkReloadsCorners) and the per-element stages'
// (WalkKeepsCorners) must end on the same triangle with the same contact:
// the CUDA tests compare those paths' results, this checks the walk alone.
TEST_CASE("cpu: the collision walk gives the same contact whichever way it keeps a neighbour", "[sim]") {
  const SphereBody sphere;
  const BodyTopology& topo = sphere.topo;
  const int nv = sphere.nv;
  const BodyView view = sphere.view();
  // Points 0.2 to 0.4 m from the centre, each walking from a triangle near
  // it (its nearest vertex's first triangle), so that most walks take steps.
  std::uint32_t state = 12345u;
  auto uniform = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 16777216.f;
  };
  int moved = 0, stopped_on_edge = 0;
  for (int q = 0; q < 2000; ++q) {
    const Vec3 dir = normalize_or_zero(Vec3{uniform() - 0.5f, uniform() - 0.5f, uniform() - 0.5f});
    const Vec3 p = dir * (0.2f + 0.2f * uniform());
    const int start = topo.vertex_corners[topo.vertex_offsets[(q * 37) % nv]] / 3;
    int t_keep = start, t_reload = start;
    const BodyContact keep = walk_to_nearest<WalkKeepsCorners>(view, t_keep, load_corners(view, start), p);
    const BodyContact reload = walk_to_nearest<WalkReloadsCorners>(view, t_reload, load_corners(view, start), p);
    INFO("point " << q);
    REQUIRE(t_keep == t_reload);
    REQUIRE(keep.tri == reload.tri);
    REQUIRE(keep.distance == reload.distance);  // bitwise
    REQUIRE(keep.point == reload.point);
    REQUIRE(keep.normal == reload.normal);
    REQUIRE(keep.feature == reload.feature);
    moved += t_keep != start ? 1 : 0;
    stopped_on_edge += keep.feature != TriangleFeature::face ? 1 : 0;
  }
  // The walks took steps and ended on edges and vertices too.
  REQUIRE(moved > 500);
  REQUIRE(stopped_on_edge > 50);
}

// A walk ends on a triangle nearer than its neighbours, which need not be
// the nearest: from a candidate left on the sphere's far side, the walk
// stops at once and says the vertex is deep inside. The collision then asks
// the S-BVH for the nearest triangle, which decides.
TEST_CASE("cpu: the collision trusts a walk that ends inside only once the nearest triangle agrees", "[sim]") {
  const SphereBody sphere;
  const BodyView view = sphere.view();
  const int far_side = sphere.farthest_along(Vec3{-1.f, 0.f, 0.f});
  const float thickness = 0.01f;
  const std::vector<float> inv_mass = {1.f};
  const std::vector<Attachment> attach = {Attachment{0, -1, 0.f, 0.f, 0.f, 0.f}};
  std::vector<int> candidate(1), contact(1);
  const Collide<BruteForceView> collide{inv_mass.data(), attach.data(), view, candidate.data(), thickness,
                                        0.f, 0.f, contact.data(), sphere.bvh()};
  // Collides a vertex at p, at rest, whose candidate is the far side's
  // triangle; returns whether it moved.
  auto collide_from_far_side = [&](Vec3& p) {
    candidate[0] = far_side;
    Vec3 p_prev = p;
    return collide.resolve(0, p, p_prev, collide.ahead(0));
  };
  SECTION("5 cm outside: left alone") {
    const Vec3 start{0.35f, 0.01f, 0.02f};
    const int near_side = sphere.nearest_to(start);
    int t = far_side;
    REQUIRE(walk_to_nearest(view, t, load_corners(view, far_side), start).distance < -0.5f);  // the walk alone
    Vec3 p = start;
    REQUIRE_FALSE(collide_from_far_side(p));
    REQUIRE(p == start);
    REQUIRE(contact[0] == -1);
    REQUIRE(candidate[0] == near_side);  // the walk goes on from the nearest
  }
  SECTION("5 mm inside: pushed out to the thickness on the near side") {
    Vec3 p{0.295f, 0.01f, 0.02f};
    const int near_side = sphere.nearest_to(p);
    REQUIRE(triangle_contact(view, near_side, p).distance < 0.f);
    REQUIRE(collide_from_far_side(p));
    REQUIRE(contact[0] == near_side);
    REQUIRE(candidate[0] == near_side);
    REQUIRE(triangle_contact(view, near_side, p).distance == Approx(thickness).margin(1e-6));
  }
}

// The same for the face collisions' samples, which walk from their
// vertices' candidates.
TEST_CASE("cpu: a face sample's push follows the nearest triangle where its walk ends inside", "[sim]") {
  const SphereBody sphere;
  const BodyView view = sphere.view();
  const int far_side = sphere.farthest_along(Vec3{-1.f, 0.f, 0.f});
  const float thickness = 0.01f;
  const std::vector<float> inv_mass(3, 1.f);
  const std::vector<Tri> samples = {Tri{0, 1, 2}};  // the triangle's centroid
  const std::vector<int> candidate(3, far_side);
  auto push_at = [&](float x) {
    // A small cloth triangle whose centroid is (x, 0.01, 0.02).
    const std::vector<Vec3> cloth = {{x, 0.f, 0.01f}, {x, 0.02f, 0.01f}, {x, 0.01f, 0.04f}};
    std::vector<Vec3> push(1);
    const FaceCollide<BruteForceView> faces{cloth.data(), nullptr,      inv_mass.data(), samples.data(),
                                            candidate.data(), view,     sphere.bvh(),    thickness,
                                            push.data()};
    faces(0);
    return push[0];
  };
  const Vec3 outside{0.35f, 0.01f, 0.02f}, inside{0.295f, 0.01f, 0.02f};
  int t = far_side;
  REQUIRE(walk_to_nearest(view, t, load_corners(view, far_side), outside).distance < -0.5f);  // the walk alone
  REQUIRE(push_at(outside.x) == Vec3{0.f, 0.f, 0.f});
  const int near_side = sphere.nearest_to(inside);
  REQUIRE(triangle_contact(view, near_side, inside).distance < 0.f);
  REQUIRE(triangle_contact(view, near_side, inside + push_at(inside.x)).distance == Approx(thickness).margin(1e-6));
}

// A feature point can be carried deeper into another part than the search
// reach (the motion that sets the reach leaves out its jump): its search
// reaches as far as its previous candidate instead.
TEST_CASE("cpu: a feature point deeper inside than the reach still finds its nearest triangle", "[sim]") {
  const SphereBody sphere;
  const float radius = 0.02f;  // the reach of a vertex at rest
  const Vec3 before{0.31f, 0.01f, 0.02f}, p{0.27f, 0.01f, 0.02f};  // 1 cm outside, then 3 cm inside
  const std::vector<Vec3> x = {p}, x_prev = {p};
  const std::vector<float> inv_mass = {1.f};
  const std::vector<Attachment> attach = {Attachment{0, -1, 0.f, 0.f, 0.f, 0.f}};
  const int nearest = sphere.nearest_to(p);
  REQUIRE(point_triangle_distance2(sphere.view(), nearest, p) > radius * radius);  // beyond the reach
  auto candidate_for = [&](int feature_point) {
    std::vector<int> candidate = {sphere.nearest_to(before)};
    const std::vector<int> driver = {feature_point};
    ContactCandidates<BruteForceView>{x.data(),     x_prev.data(), inv_mass.data(),  attach.data(),
                                      nullptr,      sphere.view(), sphere.bvh(),     radius,
                                      25.f,         candidate.data(), driver.data()}(0);
    return candidate[0];
  };
  REQUIRE(candidate_for(-1) == -1);  // no feature point: nothing within reach
  REQUIRE(candidate_for(0) == nearest);
}

namespace {
// Records a frame program's stages, by what each runs per element, without
// running them: the schedule of ClothFrame::run. Branches: an executor
// with a second stream (LaunchExec's), or without (the fused kernels').
template <bool Branches>
struct ScheduleRecorderOf {
  static constexpr bool has_second_stream = Branches;
  std::vector<std::string> stages;
  std::string branch;  // "side:" or "main:" inside fork_join

  template <class F>
  void for_each(int, const F& f) {
    stages.push_back(branch + name(f));
  }
  template <class F>
  void for_each_colour(const int*, int, const F&) {
    stages.push_back(branch + "colours");
  }
  template <class Side, class Main>
  void fork_join(const Side& side, const Main& main) {
    REQUIRE(branch.empty());  // no branch inside a branch
    branch = "side:";
    side(*this);
    branch = "main:";
    main(*this);
    branch.clear();
  }

  template <class A, class B>
  static std::string name(const Chain<A, B>& c) {
    return name(c.first) + "+" + name(c.then);
  }
  template <class I, class V, class W>
  static std::string name(const JacobiSubstep<I, V, W>&) {
    return "jacobi";
  }
  template <class I, class V, class W>
  static std::string name(const TetherCollide<I, V, W>&) {
    return "finish";
  }
  template <class V>
  static std::string name(const ContactCandidates<V>&) {
    return "query";
  }
  template <class V>
  static std::string name(const StartRefresh<V>&) {
    return "start";
  }
  template <class V>
  static std::string name(const FinishRefresh<V>&) {
    return "answer";
  }
  static std::string name(const TakeRefreshed&) { return "take"; }
  template <class I>
  static std::string name(const Integrate<I>&) {
    return "integrate";
  }
  template <class V>
  static std::string name(const FaceCollide<V>&) {
    return "faces";
  }
  static std::string name(const FaceGather&) { return "faces-gather"; }
  template <class F>
  static std::string name(const F&) {
    return "other";
  }
};
using ScheduleRecorder = ScheduleRecorderOf<true>;

// The last stage of each iteration (the one with the solver's collision),
// in order, and the stages of the side branches with the iteration whose
// last stage came before them.
struct IterationEnds {
  std::vector<std::string> ends;
  std::vector<std::pair<int, std::string>> side;
};
IterationEnds iteration_ends(const std::vector<std::string>& stages) {
  IterationEnds r;
  for (const std::string& s : stages) {
    const std::string bare = s.substr(s.find(':') == std::string::npos ? 0 : s.find(':') + 1);
    if (s.rfind("side:", 0) == 0)
      r.side.emplace_back(static_cast<int>(r.ends.size()) - 1, bare);
    else if (bare.find("jacobi") != std::string::npos || bare.find("finish") != std::string::npos)
      r.ends.push_back(bare);
  }
  return r;
}

ClothFrame<Verlet, LbvhView> frame_schedule(bool jacobi, int iterations, int refreshes, int lead, int lag = 0) {
  ClothFrame<Verlet, LbvhView> f{};
  f.use_jacobi = jacobi;
  f.iterations = iterations;
  f.refreshes = refreshes;
  f.spacing = refreshes > 0 ? (iterations - 1 + refreshes - 1) / refreshes : 1;  // as Simulator sets it
  f.refresh_lead = lead;
  f.first_query_lag = lag;
  f.num_vertices = 10;
  return f;
}
}  // namespace

// A refresh started early (SimParams::refresh_lead) chains its queries'
// start to the last stage `lead` iterations before the one it is for,
// answers them on a branch beside the iterations between, and that
// iteration's collision takes the answers.
TEST_CASE("cpu: the schedule of refreshes started early", "[sim]") {
  const bool jacobi = GENERATE(false, true);
  INFO("jacobi " << jacobi);
  const std::string end = jacobi ? "jacobi" : "finish+integrate";
  const std::string refreshed = jacobi ? "take+jacobi" : "take+finish+integrate";
  auto ends_of = [&](int iterations, int refreshes, int lead, int lag = 0) {
    ScheduleRecorder r;
    frame_schedule(jacobi, iterations, refreshes, lead, lag).run(r);
    return iteration_ends(r.stages);
  };
  auto last = [&](const std::string& s) {  // Gauss-Seidel's last iteration has no integration after it
    return jacobi ? s : s.substr(0, s.size() - std::string("+integrate").size());
  };

  SECTION("lead 0: the queries in the last stage of the iteration before") {
    const IterationEnds e = ends_of(25, 2, 0);
    REQUIRE(e.ends.size() == 25);
    REQUIRE(e.side.empty());
    for (int it = 0; it < 25; ++it) {
      INFO("iteration " << it);
      const std::string with_query = jacobi ? "jacobi+query" : "finish+query+integrate";
      REQUIRE(e.ends[it] == (it == 11 || it == 23 ? with_query : it == 24 ? last(end) : end));
    }
  }
  SECTION("lead 3: started after iterations 8 and 20, taken by 12 and 24") {
    const IterationEnds e = ends_of(25, 2, 3);
    REQUIRE(e.ends.size() == 25);
    for (int it = 0; it < 25; ++it) {
      INFO("iteration " << it);
      const std::string started = jacobi ? "jacobi+start" : "finish+start+integrate";
      const std::string expected = it == 8 || it == 20 ? started
                                   : it == 12          ? refreshed
                                   : it == 24          ? last(refreshed)
                                                       : end;
      REQUIRE(e.ends[it] == expected);
    }
    REQUIRE(e.side == std::vector<std::pair<int, std::string>>{{8, "answer"}, {20, "answer"}});
  }
  SECTION("a lead longer than the spacing allows starts after the refresh before") {
    // spacing 12: the refresh before iteration 24 starts no earlier than after 13.
    const IterationEnds e = ends_of(25, 2, 40);
    REQUIRE(e.side == std::vector<std::pair<int, std::string>>{{1, "answer"}, {13, "answer"}});
    REQUIRE(e.ends[12] == refreshed);
    REQUIRE(e.ends[24] == last(refreshed));
  }
  SECTION("without a second stream (the fused kernels): the same parts in the same order, in one sequence") {
    // Each stage's per-element parts in order, a chain split into its
    // parts. A query that does not wait is a start, its answer and a take
    // (before the end of a substep that takes it); the answer reads only the
    // start's record and the body, so it is left out. A query in place is a
    // start there, and a take before the next end of a substep, where only
    // the integration, the colours or the Jacobi steps (which read no
    // candidate) come between. Equal lists run the same parts on each vertex
    // in the same order (a chain's parts read and write only their own
    // vertex): the same results.
    auto parts = [](const std::vector<std::string>& stages) {
      std::vector<std::string> r;
      bool queried = false;  // a query in place waits for its take
      for (std::string s : stages) {
        s = s.substr(s.find(':') == std::string::npos ? 0 : s.find(':') + 1);
        for (std::size_t at = 0; at <= s.size();) {
          const std::size_t plus = std::min(s.find('+', at), s.size());
          std::string part = s.substr(at, plus - at);
          at = plus + 1;
          if (part == "answer") continue;
          if (part == "query") {
            REQUIRE_FALSE(queried);
            queried = true;
            part = "start";
          } else if (queried && (part == "finish" || part == "jacobi")) {
            r.push_back("take");
            queried = false;
          } else if (queried) {
            REQUIRE((part == "integrate" || part == "colours" || part == "other"));
          }
          r.push_back(part);
        }
      }
      return r;
    };
    for (const auto& [lead, lag] : std::vector<std::pair<int, int>>{{0, 0}, {3, 0}, {0, 1}, {0, 3}, {1, 3}, {3, 8}, {40, 0}}) {
      INFO("lead " << lead << ", lag " << lag);
      ClothFrame<Verlet, LbvhView> f = frame_schedule(jacobi, 25, 2, lead, lag);
      ScheduleRecorderOf<true> branches;
      ScheduleRecorderOf<false> one;
      f.run<SolverStages::either, false>(branches);
      f.run<SolverStages::either, false>(one);  // the fused kernels' program
      for (const std::string& s : one.stages) REQUIRE(s.rfind("side:", 0) == std::string::npos);
      REQUIRE(parts(one.stages) == parts(branches.stages));
      REQUIRE(std::count(one.stages.begin(), one.stages.end(), "answer") == 3);  // the first query, 2 refreshes
      REQUIRE(std::count(one.stages.begin(), one.stages.end(), "take") == 3);
      // Each end of a substep is one of two stages (Jacobi: one), whatever
      // the lead and the lag: the kernel's code holds no more.
      std::set<std::string> ends;
      for (const std::string& e : iteration_ends(one.stages).ends) ends.insert(e);
      REQUIRE(ends == (jacobi ? std::set<std::string>{"jacobi"} : std::set<std::string>{"finish", "finish+integrate"}));
    }
  }
  SECTION("Faces false leaves out the face collisions, two stages an iteration, alone") {
    ClothFrame<Verlet, LbvhView> f = frame_schedule(jacobi, 25, 2, 3, 2);
    f.num_face_samples = 4;
    ScheduleRecorder all, without;
    f.run(all);
    f.run<SolverStages::either, false>(without);
    std::vector<std::string> expected;
    for (const std::string& s : all.stages)
      if (s.find("faces") == std::string::npos) expected.push_back(s);
    REQUIRE(expected.size() == all.stages.size() - 50);
    REQUIRE(without.stages == expected);
  }
  SECTION("the first query lagging 3: started in the first stage, taken by iteration 2") {
    ScheduleRecorder r;
    frame_schedule(jacobi, 25, 2, 0, 3).run(r);
    const std::string first = jacobi ? "other+start+other" : "other+start+integrate";
    REQUIRE(r.stages[1] == first);  // after the feature points
    const IterationEnds e = iteration_ends(r.stages);
    REQUIRE(e.ends.size() == 25);
    REQUIRE(e.side == std::vector<std::pair<int, std::string>>{{-1, "answer"}});  // beside iterations 0 to 2
    for (int it = 0; it < 25; ++it) {
      INFO("iteration " << it);
      const std::string with_query = jacobi ? "jacobi+query" : "finish+query+integrate";
      REQUIRE(e.ends[it] == (it == 2 ? refreshed : it == 11 || it == 23 ? with_query : it == 24 ? last(end) : end));
    }
  }
  SECTION("the first query lagging, and the refreshes started early") {
    const IterationEnds e = ends_of(25, 2, 3, 8);  // the first refresh starts after iteration 8
    REQUIRE(e.side == std::vector<std::pair<int, std::string>>{{-1, "answer"}, {8, "answer"}, {20, "answer"}});
    REQUIRE(e.ends[7] == refreshed);
    REQUIRE(e.ends[8] == (jacobi ? "jacobi+start" : "finish+start+integrate"));
    REQUIRE(e.ends[12] == refreshed);
    REQUIRE(e.ends[24] == last(refreshed));
  }
  SECTION("the largest lag: the iterations before the first refresh starts") {
    REQUIRE(frame_schedule(jacobi, 25, 2, 0).largest_first_query_lag() == 11);
    REQUIRE(frame_schedule(jacobi, 25, 2, 3).largest_first_query_lag() == 8);
    REQUIRE(frame_schedule(jacobi, 25, 0, 0).largest_first_query_lag() == 24);
    REQUIRE(frame_schedule(jacobi, 1, 0, 0).largest_first_query_lag() == 0);
    // A frame asked for more takes the largest (the Simulator refuses it).
    const IterationEnds e = ends_of(25, 2, 3, 40);
    REQUIRE(e.ends[7] == refreshed);
    REQUIRE(e.side.size() == 3);
  }
  SECTION("too few iterations between refreshes for a lead: in the iteration before") {
    const IterationEnds e = ends_of(5, 2, 3);  // spacing 2
    REQUIRE(e.side.empty());
    REQUIRE(e.ends.size() == 5);
    REQUIRE(e.ends[1] == (jacobi ? "jacobi+query" : "finish+query+integrate"));
    REQUIRE(e.ends[3] == (jacobi ? "jacobi+query" : "finish+query+integrate"));
  }
}

namespace {
// A count of iterations of the frame's schedule (refresh_lead,
// first_query_lag): its range (-1: the solver's), on every frame path.
void require_schedule_count_checked(int SimParams::*count, const std::string& name) {
  SimParams p;
  REQUIRE(p.*count == -1);
  REQUIRE_NOTHROW(p.validate());
  p.*count = -2;
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains(name + " must be in [0, 10000], or -1 for the solver's, got -2"));
  p.*count = 10001;
  REQUIRE_THROWS_WITH(p.validate(), Catch::Contains(name + " must be in [0, 10000], or -1 for the solver's, got 10001"));
  p.*count = 3;
  REQUIRE_NOTHROW(p.validate());
  p.frame_path = FramePath::fused;  // the fused paths answer the queries where they start
  REQUIRE_NOTHROW(p.validate());
}
}  // namespace

TEST_CASE("cpu: refresh_lead is checked", "[sim]") {
  require_schedule_count_checked(&SimParams::refresh_lead, "refresh_lead");

  // A lead that a refresh of the frame cannot take whole (25 iterations, 2
  // refreshes: 12 apart, the first after iteration 11) is refused by name.
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 16, 8);
  const TriMesh cloth = make_grid(4, 4, 0.2f, 0.2f, 0.4f);
  SimParams q;
  q.refresh_lead = 10;
  REQUIRE_NOTHROW(CpuVerlet(scenarios::garment_of(cloth), scenarios::body_of(sphere), q));
  q.refresh_lead = 11;
  REQUIRE_THROWS_WITH(CpuVerlet(scenarios::garment_of(cloth), scenarios::body_of(sphere), q),
                      Catch::Contains("refresh_lead 11: with 25 iterations and 2 contact refreshes, a refresh can start "
                                      "at most 10 iterations early"));
  q.contact_refreshes = 0;
  q.refresh_lead = 1;
  REQUIRE_THROWS_WITH(CpuVerlet(scenarios::garment_of(cloth), scenarios::body_of(sphere), q),
                      Catch::Contains("at most 0 iterations early"));
}

// A frame whose first collisions use last frame's candidates
// (SimParams::first_query_lag 3; the first frame's are found where the
// garment starts) keeps the cloth out of a sphere that rises into it. (Its
// positions are not compared with a frame whose query comes first: moving
// the thickness by 0.01 mm moves this cloth's hem by 2 to 4 cm.) A lag of
// 1 gives the frames of 0 to the bit: the first collision takes the
// answers.
TEST_CASE("cpu: the first query lagging keeps the cloth out", "[sim]") {
  using namespace scenarios;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  const RisingSphere scene;
  const TriMesh &sphere = scene.sphere, &cloth = scene.cloth;
  SimParams p = with_solver(SimParams{}, solver);
  p.first_query_lag = 0;
  CpuVerlet first(garment_of(cloth), body_of(sphere), p);
  p.first_query_lag = 1;
  CpuVerlet one(garment_of(cloth), body_of(sphere), p);
  p.first_query_lag = 3;
  CpuVerlet sim(garment_of(cloth), body_of(sphere), p);
  bool differs = false;
  for (int f = 1; f <= 10; ++f) {
    const MatrixX3f body = scene.pose(f);
    first.step(body);
    one.step(body);
    sim.step(body);
    INFO("frame " << f);
    const QualityMetrics q = sim.measure();
    REQUIRE(q.finite);
    REQUIRE(q.inside == 0);
    REQUIRE(q.max_speed < 50.0);  // the explosion check's bound
    REQUIRE(sim.stats().contacts > 0);  // the cloth lies on the sphere
    REQUIRE(one.positions() == first.positions());
    differs = differs || sim.positions() != first.positions();
  }
  REQUIRE(differs);  // a lag of 3 has collisions before the answers
}

// The solver's schedule (-1, the default): Gauss-Seidel's lag 1 (the
// frames of 0), Jacobi's lag 8, shortened where the iterations allow less;
// a value given is taken as it is, and checked.
TEST_CASE("cpu: the solver's query schedule", "[sim]") {
  using namespace scenarios;
  SimParams p;
  REQUIRE(p.query_schedule_asked().refresh_lead == 0);
  REQUIRE(p.query_schedule_asked().first_query_lag == 1);
  p.solver = Solver::jacobi;
  REQUIRE(p.query_schedule_asked().refresh_lead == 0);
  REQUIRE(p.query_schedule_asked().first_query_lag == 8);
  p.first_query_lag = 2;
  REQUIRE(p.query_schedule_asked().first_query_lag == 2);
  REQUIRE(p.query_schedule_asked().refresh_lead == 0);

  const RisingSphere scene;
  const TriMesh &sphere = scene.sphere, &cloth = scene.cloth;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  const SimParams automatic = with_solver(SimParams{}, solver);
  SimParams given = automatic, none = automatic;
  given.refresh_lead = 0;
  given.first_query_lag = solver == Solver::jacobi ? 8 : 1;
  none.refresh_lead = none.first_query_lag = 0;
  CpuVerlet a(garment_of(cloth), body_of(sphere), automatic), g(garment_of(cloth), body_of(sphere), given),
      n(garment_of(cloth), body_of(sphere), none);
  bool differs = false;
  for (int f = 1; f <= 6; ++f) {
    const MatrixX3f body = scene.pose(f);
    a.step(body);
    g.step(body);
    n.step(body);
    REQUIRE(a.positions() == g.positions());
    differs = differs || a.positions() != n.positions();
  }
  REQUIRE(differs == (solver == Solver::jacobi));  // a lag of 1 gives the frames of 0

  // 5 iterations, 2 refreshes (before iterations 2 and 4): no room for a
  // lead, nor a lag past 1. The solver's is shortened; a value given is refused.
  SimParams few = automatic;
  few.iterations = 5;
  REQUIRE_NOTHROW(CpuVerlet(garment_of(cloth), body_of(sphere), few));
  few.first_query_lag = 2;
  REQUIRE_THROWS_WITH(CpuVerlet(garment_of(cloth), body_of(sphere), few), Catch::Contains("at most 1 iterations"));
  few.first_query_lag = -1;
  few.refresh_lead = 1;
  REQUIRE_THROWS_WITH(CpuVerlet(garment_of(cloth), body_of(sphere), few), Catch::Contains("at most 0 iterations early"));
}

TEST_CASE("cpu: first_query_lag is checked", "[sim]") {
  require_schedule_count_checked(&SimParams::first_query_lag, "first_query_lag");

  // Its answers are taken before the first refresh starts: after iteration
  // 11 with the defaults, after 8 with the refreshes started 3 early.
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 16, 8);
  const TriMesh cloth = make_grid(4, 4, 0.2f, 0.2f, 0.4f);
  auto make = [&](int lag, int lead, int refreshes) {
    SimParams q;
    q.first_query_lag = lag;
    q.refresh_lead = lead;
    q.contact_refreshes = refreshes;
    return CpuVerlet(scenarios::garment_of(cloth), scenarios::body_of(sphere), q);
  };
  REQUIRE_NOTHROW(make(11, 0, 2));
  REQUIRE_THROWS_WITH(make(12, 0, 2), Catch::Contains("first_query_lag 12: with 25 iterations and 2 contact refreshes "
                                                      "and a refresh_lead of 0, at most 11 iterations"));
  REQUIRE_NOTHROW(make(8, 3, 2));
  REQUIRE_THROWS_WITH(make(9, 3, 2), Catch::Contains("at most 8 iterations can run before the first refresh starts"));
  REQUIRE_NOTHROW(make(24, 0, 0));
  REQUIRE_THROWS_WITH(make(25, 0, 0), Catch::Contains("at most 24 iterations"));
}

// The three parts of a refresh started early: the query kept where the
// iteration it starts after left the vertex, answered as ContactCandidates
// would answer it there (not where the vertex is when the answer comes),
// and that answer the candidate the solver's end of a substep reads.
TEST_CASE("cpu: a refresh started early answers the query of where it started", "[sim]") {
  const SphereBody sphere;
  const Vec3 at_start{0.305f, 0.01f, 0.02f}, later{-0.01f, 0.305f, 0.02f};  // 5 mm outside, a quarter turn apart
  std::vector<Vec3> x = {at_start}, x_prev = {at_start};
  const std::vector<float> inv_mass = {1.f};
  const std::vector<Attachment> attach = {Attachment{0, -1, 0.f, 0.f, 0.f, 0.f}};
  const std::vector<int> no_feature_point = {-1};
  std::vector<int> candidate = {-1};
  const ContactCandidates<BruteForceView> candidates{x.data(),      x_prev.data(), inv_mass.data(), attach.data(),
                                                     nullptr,       sphere.view(), sphere.bvh(),    0.02f,
                                                     25.f,          candidate.data(), no_feature_point.data()};
  std::vector<RefreshQuery> query(1);
  std::vector<int> refreshed = {-7};
  StartRefresh<BruteForceView>{candidates, query.data(), refreshed.data()}(0);
  REQUIRE(refreshed[0] == -1);  // the candidate the query starts from
  x[0] = x_prev[0] = later;     // the iterations beside the query move the vertex
  FinishRefresh<BruteForceView>{candidates, query.data(), refreshed.data()}(0);
  REQUIRE(refreshed[0] == sphere.nearest_to(at_start));
  REQUIRE(refreshed[0] != sphere.nearest_to(later));
  std::vector<int> direct = {-1};
  x[0] = x_prev[0] = at_start;
  ContactCandidates<BruteForceView> now = candidates;
  now.candidate = direct.data();
  now(0);
  REQUIRE(refreshed[0] == direct[0]);  // the same query

  struct SeenCandidate {  // stands for the solver's end of a substep
    const int* candidate;
    int* seen;
    void operator()(int i) const { seen[i] = candidate[i]; }
  };
  std::vector<int> seen = {-2};
  candidate[0] = sphere.nearest_to(later);  // what the walks had left
  chain(TakeRefreshed{refreshed.data(), candidate.data()}, SeenCandidate{candidate.data(), seen.data()})(0);
  REQUIRE(seen[0] == refreshed[0]);
  REQUIRE(candidate[0] == refreshed[0]);
}
