// GPU tests (label `cuda`). Built with the host compiler against tryon::cuda.
// They fail, not skip, when no device is present: CI leaves the label out
// only on machines without a GPU.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "tree_checks.hpp"
#include "scenarios.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/cuda.hpp"

using namespace tryon;
using namespace bvh_cases;

namespace {
void require_device() {
  std::string why;
  INFO("no CUDA device: " << why);
  REQUIRE(cuda::available(&why));
}
}  // namespace

TEST_CASE("cuda: same Morton keys, topology and boxes as the CPU backend", "[cuda]") {
  require_device();
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates})
    for (int n : {1, 2, 3, 1000, 50000}) {
      INFO("layout " << static_cast<int>(layout) << " n " << n);
      const Soup s = make_soup(n, layout, 100 + n);
      const std::vector<Aabb> boxes = s.boxes();
      CpuBackend be;
      Lbvh<CpuBackend> cpu(be);
      cpu.build(boxes.data(), n);
      cuda::Lbvh gpu;
      gpu.build(boxes);
      const cuda::LbvhSnapshot g = gpu.snapshot();
      REQUIRE(g.codes == cpu.codes().to_host());
      REQUIRE(g.leaf_prim == cpu.leaf_prim().to_host());
      REQUIRE(g.parent == cpu.parent().to_host());
      if (n > 1) {
        REQUIRE(g.left == cpu.left().to_host());
        REQUIRE(g.right == cpu.right().to_host());
        check_tree(n, g.leaf_prim, g.left, g.right, g.parent, g.boxes, boxes);
        check_node_records(n, g.leaf_prim, g.left, g.right, g.boxes, boxes, g.nodes);
      }
      const auto cb = cpu.boxes().to_host();
      REQUIRE(std::memcmp(cb.data(), g.boxes.data(), cb.size() * sizeof(Aabb)) == 0);
      REQUIRE(g.status.depth == cpu.status().depth);
      // A refit, which the GPU runs in chunks of the tree (a block's
      // subtree in shared memory): the same boxes and records, twice in a
      // row (the counters carry over).
      for (int pass = 0; pass < 2; ++pass) {
        Soup m = s;
        for (Vec3& v : m.verts) v += Vec3{0.01f, -0.02f, 0.005f} * std::sin(v.x * 40.f + static_cast<float>(pass));
        const std::vector<Aabb> moved = m.boxes();
        cpu.refit(moved.data(), n);
        gpu.refit(moved);
        const cuda::LbvhSnapshot r = gpu.snapshot();
        const auto rb = cpu.boxes().to_host();
        REQUIRE(std::memcmp(rb.data(), r.boxes.data(), rb.size() * sizeof(Aabb)) == 0);
        if (n > 1) {
          const auto rn = cpu.nodes().to_host();
          REQUIRE(std::memcmp(rn.data(), r.nodes.data(), rn.size() * sizeof(LbvhNode)) == 0);
        }
      }
    }
}

TEST_CASE("cuda: queries equal brute force exactly, after build and refit", "[cuda]") {
  require_device();
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates}) {
    const int n = 20000;
    Soup s = make_soup(n, layout, 7);
    cuda::Lbvh gpu;
    gpu.build(s.boxes());
    const auto pts = random_points(5000, 8);
    for (int pass = 0; pass < 2; ++pass) {
      for (float radius : {0.05f, 0.3f, 1e9f}) {
        const auto want = brute_nearest(s, pts, radius);
        for (int lanes : {0, 1, 4, 8, 16, 32}) {
          INFO("radius " << radius << ", " << lanes << " threads a query");
          cuda::set_query_lanes(lanes);
          const auto got = gpu.nearest_triangles(s.verts, s.tris, pts, radius);
          for (std::size_t i = 0; i < pts.size(); ++i) {
            REQUIRE(got[i].prim == want[i].prim);
            REQUIRE(got[i].distance2 == want[i].distance2);
          }
        }
        cuda::set_query_lanes(0);
      }
      const auto queries = random_queries(1000, 9, 0.05f);
      std::vector<int> counts, hits;
      gpu.overlaps(queries, 256, counts, hits);
      const auto want = brute_overlaps(s.boxes(), queries);
      const auto got = sorted_hits(counts, hits, 256);
      for (std::size_t q = 0; q < queries.size(); ++q) {
        REQUIRE(counts[q] == static_cast<int>(want[q].size()));
        if (counts[q] <= 256) REQUIRE(got[q] == want[q]);
      }
      // Second pass: after a refit of moved triangles.
      for (Vec3& v : s.verts) v += Vec3{0.01f, -0.02f, 0.005f} * std::sin(v.x * 40.f);
      gpu.refit(s.boxes());
    }
  }
}

TEST_CASE("cuda: overflow is reported and NaN is a clear error", "[cuda]") {
  require_device();
  const Soup s = make_soup(2000, Layout::clustered, 9);
  cuda::Lbvh gpu;
  gpu.build(s.boxes());
  std::vector<int> counts, hits;
  gpu.overlaps({Aabb{{0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}}}, 16, counts, hits);
  REQUIRE(counts[0] == 2000);
  std::vector<Aabb> boxes = s.boxes();
  boxes[5].lo.x = std::nanf("");
  REQUIRE_THROWS_WITH(gpu.build(boxes), Catch::Contains("NaN or Inf"));
  std::vector<Aabb> same(100000, Aabb{{0.5f, 0.5f, 0.5f}, {0.6f, 0.6f, 0.6f}});
  gpu.build(same);
  REQUIRE(gpu.snapshot().status.depth <= 18);
}

using GpuVerlet = cuda::Simulator<Verlet, Lbvh>;
using GpuXpbd = cuda::Simulator<Xpbd, Lbvh>;

TEST_CASE("cuda: free fall", "[cuda]") {
  require_device();
  scenarios::free_fall<GpuVerlet>();
  scenarios::free_fall<GpuXpbd>();
  scenarios::free_fall<GpuVerlet>(scenarios::jacobi_params());
}
TEST_CASE("cuda: hanging cloth", "[cuda]") {
  require_device();
  scenarios::hanging_cloth<GpuVerlet>();
  scenarios::hanging_cloth<GpuXpbd>();
}
TEST_CASE("cuda: long-range attachments", "[cuda]") {
  require_device();
  scenarios::long_range_attachments<GpuVerlet>();
}
TEST_CASE("cuda: drape on a sphere and a box", "[cuda]") {
  require_device();
  scenarios::drape_sphere<GpuVerlet>();
  scenarios::drape_box<GpuVerlet>();
}
TEST_CASE("cuda: feature points stop tunnelling", "[cuda]") {
  require_device();
  const auto with = scenarios::fast_motion<GpuVerlet>(true);
  const auto without = scenarios::fast_motion<GpuVerlet>(false);
  REQUIRE(with.max_inside == 0);
  REQUIRE(with.lowest_over_plate > 0.f);
  REQUIRE(without.below_plate > 200);  // of 625: the plate went through the cloth
}
TEST_CASE("cuda: attachment", "[cuda]") {
  require_device();
  scenarios::attachment<GpuVerlet>();
}
TEST_CASE("cuda: attached vertices in a crease end outside the body", "[cuda]") {
  require_device();
  scenarios::attached_crease<GpuVerlet>();
  scenarios::attached_crease<GpuVerlet>(scenarios::jacobi_params());
}

TEST_CASE("cuda: attached vertices that a limb passes through end outside it", "[cuda]") {
  require_device();
  scenarios::attached_limb<GpuVerlet>();
  scenarios::attached_limb<GpuVerlet>(scenarios::jacobi_params());
}
TEST_CASE("cuda: determinism", "[cuda]") {
  require_device();
  scenarios::determinism<GpuVerlet>();
  scenarios::determinism<GpuVerlet>(scenarios::jacobi_params());
}
TEST_CASE("cuda: stage times lie within the frame", "[cuda]") {
  require_device();
  scenarios::stage_times<GpuVerlet>(false);  // the D-BVH's branch runs beside the S-BVH's
}
TEST_CASE("cuda: bad input", "[cuda]") {
  require_device();
  scenarios::bad_input<GpuVerlet>();
}

TEST_CASE("cuda: a skinned body is posed on the GPU", "[cuda]") {
  require_device();
  scenarios::skinned_body<GpuVerlet>();
}

// Out of GPU memory is a clear error, and what was allocated before it is
// given back.
TEST_CASE("cuda: out of GPU memory is a clear error with nothing leaked", "[cuda]") {
  require_device();
  using namespace scenarios;
  const RisingSphere scene;
  const TriMesh &sphere = scene.sphere, &cloth = scene.cloth;
  const std::size_t before = cuda::memory_in_use();
  cuda::set_memory_limit(before + 64 * 1024);
  REQUIRE_THROWS_WITH(GpuVerlet(garment_of(cloth), body_of(sphere), SimParams{}),
                      Catch::Contains("out of GPU memory") && Catch::Contains("set_memory_limit"));
  cuda::set_memory_limit(0);
  REQUIRE(cuda::memory_in_use() == before);
  {
    GpuVerlet sim(garment_of(cloth), body_of(sphere), SimParams{});
    sim.step(moved(sphere, {0.f, 0.001f, 0.f}));
    const std::size_t after_first = cuda::memory_in_use();
    REQUIRE(after_first > before);
    for (int f = 2; f <= 20; ++f) sim.step(moved(sphere, {0.f, 0.001f * f, 0.f}));
    REQUIRE(cuda::memory_in_use() == after_first);  // no allocation in step()
  }
  REQUIRE(cuda::memory_in_use() == before);
}

namespace {
// Where the CPU's and the GPU's triangle for vertex i differ, both must be
// triangles (not -1) whose measure(triangle, i) agrees within 1e-6 m: a tie,
// which the backends may break either way. Ties must be rare (at most 1 %
// of the vertices). Returns their count. `what` names the triangles.
template <class Measure>
std::size_t require_same_up_to_ties(const std::vector<int>& cpu, const std::vector<int>& gpu, const char* what,
                                    Measure&& measure) {
  REQUIRE(cpu.size() == gpu.size());
  std::size_t ties = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    if (cpu[i] == gpu[i]) continue;
    INFO("vertex " << i << ": CPU " << what << " " << cpu[i] << ", GPU " << gpu[i]);
    REQUIRE(cpu[i] >= 0);
    REQUIRE(gpu[i] >= 0);
    const int v = static_cast<int>(i);
    REQUIRE(std::fabs(measure(cpu[i], v) - measure(gpu[i], v)) <= 1e-6f);
    ++ties;
  }
  REQUIRE(ties * 100 <= cpu.size());
  return ties;
}

Vec3 row(const MatrixX3f& m, int i) { return Vec3{m(i, 0), m(i, 1), m(i, 2)}; }

// The CPU's and the GPU's contact triangles are the same, except where a
// vertex is equally near two triangles (over the edge they share): there
// the distance does not say which one a backend keeps (the order its query
// or walk meets them, or the last bit of a position). There both must be
// contacts at the same distance from the vertex (x).
std::size_t require_same_contacts(const std::vector<int>& cpu, const std::vector<int>& gpu, const MatrixX3f& x,
                                  const TriMesh& body, const MatrixX3f& pose) {
  return require_same_up_to_ties(cpu, gpu, "contact", [&](int t, int i) {
    const Tri f = body.triangles[t];
    const Vec3 p = row(x, i);
    return length(closest_point_on_triangle(p, row(pose, f.a), row(pose, f.b), row(pose, f.c)).point - p);
  });
}

// Where a vertex lies in two triangles' swept volumes at heights equal to
// the last bits (the RisingSphere's grid and sphere are symmetric, so a
// vertex over a shared edge can be at one height above both), which of the
// two drives it does not say which one a backend keeps. There both must have
// found it a feature point, in both volumes, at the same height, from where
// it was before the frame (`x_before`; the body from `pose_before` to
// `pose`).
std::size_t require_same_feature_points(const std::vector<int>& cpu, const std::vector<int>& gpu,
                                        const MatrixX3f& x_before, const TriMesh& body, const MatrixX3f& pose_before,
                                        const MatrixX3f& pose, float thickness) {
  return require_same_up_to_ties(cpu, gpu, "feature-point triangle", [&](int t, int i) {
    const Tri f = body.triangles[t];
    float h = 0.f;
    const bool inside = in_swept_prism(row(x_before, i), row(pose_before, f.a), row(pose_before, f.b),
                                       row(pose_before, f.c), row(pose, f.a), row(pose, f.b), row(pose, f.c),
                                       thickness, h);
    REQUIRE(inside);
    return std::fabs(h);
  });
}
}  // namespace

// CPU and GPU agree per stage (feature-point and contact sets, every frame)
// and on the positions after 10 frames within 1e-5 of the garment's size.
TEST_CASE("cuda: the GPU agrees with the CPU backend", "[cuda]") {
  require_device();
  using namespace scenarios;
  const RisingSphere scene;
  const TriMesh &sphere = scene.sphere, &cloth = scene.cloth;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  // 3: the refreshes' queries (lead), or the frame's first query (lag), on
  // a second stream, beside three iterations; 8, beside eight (Jacobi's
  // default lag); -1, the solver's own.
  const auto [lead, lag] =
      GENERATE(table<int, int>({{0, 0}, {3, 0}, {0, 3}, {3, 3}, {0, 8}, {3, 8}, {-1, -1}}));
  INFO("solver " << solver_name(solver) << ", refresh lead " << lead << ", first query lag " << lag);
  SimParams p = with_solver(SimParams{}, solver);
  p.refresh_lead = lead;
  p.first_query_lag = lag;
  Simulator<CpuBackend, Verlet, Lbvh> cpu(garment_of(cloth), body_of(sphere), p);
  GpuVerlet gpu(garment_of(cloth), body_of(sphere), p);
  int feature_points = 0;
  std::size_t ties = 0, feature_ties = 0;
  for (int f = 1; f <= 10; ++f) {
    const MatrixX3f body = scene.pose(f), x_before = gpu.positions();
    cpu.step(body);
    gpu.step(body);
    INFO("frame " << f);
    feature_ties += require_same_feature_points(cpu.feature_point_triangles(), gpu.feature_point_triangles(),
                                                x_before, sphere, scene.pose(f - 1), body, p.thickness);
    ties += require_same_contacts(cpu.contact_triangles(), gpu.contact_triangles(), gpu.positions(), sphere, body);
    feature_points += gpu.stats().feature_points;
  }
  REQUIRE(feature_points > 0);  // the stage was exercised
  const MatrixX3f a = cpu.positions(), b = gpu.positions();
  const double scale = 1.0;  // the garment is 1 m across
  const double difference = (a - b).cwiseAbs().maxCoeff();
  // Printed with every run: how far the backends are from agreeing to the bit.
  WARN("solver " << solver_name(solver) << ", refresh lead " << lead << ", first query lag " << lag
                 << ": largest CPU-GPU position difference " << difference << " m, contacts differing at ties "
                 << ties << ", feature points differing at ties " << feature_ties);
  // A contact taken on the other triangle of a tie pushes the vertex along
  // that triangle's normal: the sphere's neighbouring normals differ by about
  // 11 degrees, so the push differs by a fifth of its depth (run 6, Jacobi:
  // just over 1e-5 m, where run 5 had found 2 tied contacts). Without ties,
  // 1e-5 of the garment's size.
  const double allowed = (ties > 0 ? 1e-4 : 1e-5) * scale;
  REQUIRE(difference <= allowed);
}

// A lag of 1 runs only the first iteration's constraint stages beside the
// frame's first query, whose answers that iteration's collision takes: the
// frames of a lag of 0, to the bit, on a second stream too.
TEST_CASE("cuda: the first query lagging 1 gives the frames of 0", "[cuda]") {
  require_device();
  using namespace scenarios;
  const RisingSphere scene;
  const TriMesh &sphere = scene.sphere, &cloth = scene.cloth;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  SimParams p = with_solver(SimParams{}, solver);
  p.first_query_lag = 0;
  GpuVerlet first(garment_of(cloth), body_of(sphere), p);
  p.first_query_lag = 1;
  GpuVerlet one(garment_of(cloth), body_of(sphere), p);
  int contacts = 0;
  for (int f = 1; f <= 10; ++f) {
    const MatrixX3f body = scene.pose(f);
    first.step(body);
    one.step(body);
    INFO("frame " << f);
    REQUIRE(one.contact_triangles() == first.contact_triangles());
    REQUIRE(one.positions() == first.positions());
    contacts += one.stats().contacts;
  }
  REQUIRE(contacts > 0);  // the cloth lies on the sphere
}

namespace {
// Positions agree within 1e-5 of the garment's size (0.9 m).
void require_close(const MatrixX3f& a, const MatrixX3f& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE((a - b).cwiseAbs().maxCoeff() <= 1e-5 * 0.9);
}
SimParams with_path(SimParams p, FramePath path) {
  p.frame_path = path;
  return p;
}
}  // namespace

// The fused path (one block runs the cloth stages) gives the frames of the
// multi-kernel path: the same feature points and contacts every frame, over
// every kind of frame (rebuilds of either tree, both, none), each replayed
// from its CUDA graph.
// With the solver's lead and lag (-1: Gauss-Seidel's first query lagging
// 1, Jacobi's 8) and with a lead of 1 and a lag of 3, the cluster answers
// each query where it starts, the multi-kernel path beside the iterations.
TEST_CASE("cuda: the fused and multi-kernel paths agree", "[cuda][fused]") {
  require_device();
  using namespace scenarios;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  const auto [lead, lag] = GENERATE(table<int, int>({{-1, -1}, {1, 3}}));
  INFO("solver " << solver_name(solver) << ", refresh lead " << lead << ", first query lag " << lag);
  SimParams p = with_solver(batch_params(), solver);
  p.refresh_lead = lead;
  p.first_query_lag = lag;
  for (int k = 0; k < 4; ++k) {
    INFO("pair " << k);
    const BatchPair s = batch_pair(k);
    GpuVerlet fused(s.garment, s.body, with_path(p, FramePath::fused));
    GpuVerlet multi(s.garment, s.body, with_path(p, FramePath::multi_kernel));
    REQUIRE(fused.frame_path() == FramePath::fused);
    REQUIRE(multi.frame_path() == FramePath::multi_kernel);
    int feature_points = 0;
    for (int f = 1; f <= 20; ++f) {
      fused.step(s.pose(f));
      multi.step(s.pose(f));
      REQUIRE(fused.feature_point_triangles() == multi.feature_point_triangles());
      REQUIRE(fused.contact_triangles() == multi.contact_triangles());
      REQUIRE(fused.stats().feature_points == multi.stats().feature_points);
      REQUIRE(fused.stats().contacts == multi.stats().contacts);
      feature_points += fused.stats().feature_points;
      if (f == 10) require_close(fused.positions(), multi.positions());
    }
    REQUIRE(feature_points > 0);  // the stage was exercised
    require_close(fused.positions(), multi.positions());
    // Stage times come from events inside the replayed graphs.
    REQUIRE(fused.stats().total_ms > 0.0);
    REQUIRE(multi.stats().iterations_ms > 0.0);
    REQUIRE(multi.stats().total_ms >= multi.stats().iterations_ms);
  }
}

// The block size of the per-element launches changes no result: every
// element is computed by one thread, whatever the block.
TEST_CASE("cuda: results do not depend on the threads a block", "[cuda]") {
  require_device();
  using namespace scenarios;
  REQUIRE_THROWS_WITH(cuda::set_threads_per_block(48), Catch::Contains("multiple of 32"));
  REQUIRE_THROWS_WITH(cuda::set_threads_per_block(2048), Catch::Contains("multiple of 32"));
  REQUIRE(cuda::threads_per_block() == 0);
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  const SimParams p = with_path(with_solver(batch_params(), solver), FramePath::multi_kernel);
  const BatchPair s = batch_pair(0);
  GpuVerlet small_blocks(s.garment, s.body, p), automatic(s.garment, s.body, p);
  for (int f = 1; f <= 12; ++f) {
    // The setting is read at launch (and kept by the graphs captured then).
    cuda::set_threads_per_block(32);
    REQUIRE(cuda::threads_per_block() == 32);
    small_blocks.step(s.pose(f));
    small_blocks.synchronize();
    cuda::set_threads_per_block(0);
    automatic.step(s.pose(f));
    REQUIRE(small_blocks.feature_point_triangles() == automatic.feature_point_triangles());
    REQUIRE(small_blocks.contact_triangles() == automatic.contact_triangles());
  }
  const MatrixX3f a = small_blocks.positions(), b = automatic.positions();
  REQUIRE((a - b).cwiseAbs().maxCoeff() == 0.f);
}

// The contact candidates' queries, by 1 to 32 threads each, find the same
// nearest triangles: the frames are the same to the bit.
TEST_CASE("cuda: results do not depend on the threads a query", "[cuda]") {
  require_device();
  using namespace scenarios;
  REQUIRE(cuda::query_lanes() == 0);
  REQUIRE_THROWS_WITH(cuda::set_query_lanes(3), Catch::Contains("is not 0 (automatic), 1, 4, 8, 16 or 32"));
  REQUIRE_THROWS_WITH(cuda::set_query_lanes(-8), Catch::Contains("is not 0 (automatic), 1, 4, 8, 16 or 32"));
  REQUIRE_THROWS_WITH(cuda::set_query_lanes(64), Catch::Contains("is not 0 (automatic), 1, 4, 8, 16 or 32"));
  REQUIRE(cuda::query_lanes() == 0);
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  const SimParams p = with_path(with_solver(batch_params(), solver), FramePath::multi_kernel);
  const BatchPair s = batch_pair(0);
  const std::vector<int> lanes = {1, 0, 4, 8, 16, 32};  // 0: automatic
  std::vector<std::unique_ptr<GpuVerlet>> sims;
  for (std::size_t k = 0; k < lanes.size(); ++k) sims.emplace_back(new GpuVerlet(s.garment, s.body, p));
  for (int f = 1; f <= 12; ++f) {
    for (std::size_t k = 0; k < lanes.size(); ++k) {
      // Read at launch, and kept by the graphs captured then.
      cuda::set_query_lanes(lanes[k]);
      sims[k]->step(s.pose(f));
      sims[k]->synchronize();
    }
    for (std::size_t k = 1; k < lanes.size(); ++k) {
      INFO("frame " << f << ", " << lanes[k] << " threads a query (0: automatic) against 1");
      REQUIRE(sims[k]->feature_point_triangles() == sims[0]->feature_point_triangles());
      REQUIRE(sims[k]->contact_triangles() == sims[0]->contact_triangles());
    }
  }
  cuda::set_query_lanes(0);
  // The candidates were in use: some vertices touch the body (on the CPU,
  // 50 of 441 at frame 12 with Gauss-Seidel, 70 with Jacobi).
  const std::vector<int> contacts = sims[0]->contact_triangles();
  REQUIRE(scenarios::count_marked(contacts) > 0);
  for (std::size_t k = 1; k < lanes.size(); ++k) {
    INFO(lanes[k] << " threads a query against 1");
    REQUIRE((sims[k]->positions() - sims[0]->positions()).cwiseAbs().maxCoeff() == 0.f);
  }
}

namespace {
// A batch of N pairs, one launch a stage, gives the frames of N single runs.
// A test case for each solver and blocks a multiprocessor, so that each can
// run under compute-sanitizer in a process of its own.
void require_batch_equals_singles(Solver solver, int blocks_per_sm, bool face_collisions = false, int lead = -1,
                                  int lag = -1) {
  require_device();
  using namespace scenarios;
  const int pairs = 6, frames = 20;
  const BatchScenes b = batch_scenes(pairs);
  const std::vector<BatchPair>& scenes = b.pairs;
  const std::vector<Garment>& garments = b.garments;
  const std::vector<Body>& bodies = b.bodies;
  INFO("solver " << solver_name(solver) << ", blocks per multiprocessor " << blocks_per_sm << ", face collisions "
                  << face_collisions << ", refresh lead " << lead << ", first query lag " << lag);
  SimParams p = with_solver(batch_params(), solver);
  p.face_collisions = face_collisions;
  p.refresh_lead = lead;
  p.first_query_lag = lag;
  cuda::BatchSimulator<Verlet> batch(garments, bodies, p);
  // Pairs 4 and 5 wear pair 0's and pair 1's grids, pairs 3 to 5 stand on
  // spheres meshed as pairs 0 to 2's: they read those pairs' tables.
  REQUIRE(batch.garment_tables() == 4);
  REQUIRE(batch.body_tables() == 3);
  // The fused kernel has no face collisions: such a batch runs pair by pair.
  REQUIRE(batch.fused() == !face_collisions);
  if (batch.fused()) {
    REQUIRE(batch.set_blocks_per_sm(0) == 1);  // the default: one block of 1,024 threads a pair
    REQUIRE(batch.set_blocks_per_sm(blocks_per_sm) == blocks_per_sm);
  }
  std::vector<std::unique_ptr<GpuVerlet>> singles;
  for (int k = 0; k < pairs; ++k)
    singles.emplace_back(new GpuVerlet(garments[k], bodies[k], with_path(p, FramePath::multi_kernel)));
  int feature_points = 0, contacts = 0;
  for (int f = 1; f <= frames; ++f) {
    std::vector<MatrixX3f> poses;
    for (int k = 0; k < pairs; ++k) poses.push_back(scenes[k].pose(f));
    batch.step(poses);
    if (batch.fused()) REQUIRE(batch.last_frame_ms() > 0.0);  // timed from the fused launch
    const std::vector<FrameCounts> counts = batch.counts();  // every pair's, in one launch
    REQUIRE(counts.size() == static_cast<std::size_t>(pairs));
    for (int k = 0; k < pairs; ++k) {
      INFO("frame " << f << " pair " << k);
      singles[k]->step(poses[k]);
      const std::vector<int> hits = batch.feature_point_triangles(k), touching = batch.contact_triangles(k);
      REQUIRE(hits == singles[k]->feature_point_triangles());
      REQUIRE(touching == singles[k]->contact_triangles());
      REQUIRE(counts[k].feature_points == scenarios::count_marked(hits));
      REQUIRE(counts[k].contacts == scenarios::count_marked(touching));
      REQUIRE(batch.stats(k).feature_points == singles[k]->stats().feature_points);
      REQUIRE(batch.stats(k).contacts == counts[k].contacts);
      feature_points += counts[k].feature_points;
      contacts += counts[k].contacts;
    }
  }
  REQUIRE(feature_points > 0);
  REQUIRE(contacts > 0);
  for (int k = 0; k < pairs; ++k) require_close(batch.positions(k), singles[k]->positions());
  REQUIRE_THROWS_WITH(batch.step({scenes[0].pose(1)}), Catch::Contains("1 poses for 6 pairs"));
  REQUIRE_THROWS_WITH(batch.set_blocks_per_sm(1), Catch::Contains("before the first step"));
}
}  // namespace

TEST_CASE("cuda: a batch equals single runs, Gauss-Seidel, 1 block a multiprocessor", "[cuda][batch]") {
  require_batch_equals_singles(Solver::gauss_seidel, 1);
}
TEST_CASE("cuda: a batch equals single runs, Gauss-Seidel, 2 blocks a multiprocessor", "[cuda][batch]") {
  require_batch_equals_singles(Solver::gauss_seidel, 2);
}
TEST_CASE("cuda: a batch equals single runs, Jacobi, 1 block a multiprocessor", "[cuda][batch]") {
  require_batch_equals_singles(Solver::jacobi, 1);
}
TEST_CASE("cuda: a batch equals single runs, Jacobi, 2 blocks a multiprocessor", "[cuda][batch]") {
  require_batch_equals_singles(Solver::jacobi, 2);
}
// The refreshes started early (SimParams::refresh_lead) and the first query
// lagging (first_query_lag): the fused batch kernel answers the queries
// where they start, the single runs on a second stream.
TEST_CASE("cuda: a batch with refreshes started early equals single runs (Gauss-Seidel)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::gauss_seidel, 1, false, 3);
}
TEST_CASE("cuda: a batch with the first query lagging equals single runs (Gauss-Seidel)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::gauss_seidel, 1, false, 3, 2);
}
TEST_CASE("cuda: a batch with refreshes started early equals single runs (Jacobi)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::jacobi, 1, false, 3);
}
TEST_CASE("cuda: a batch with the first query lagging equals single runs (Jacobi)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::jacobi, 1, false, 3, 2);
}
// The cloth lies on spheres: its triangles' centroids and edges' midpoints
// dip inside by a fraction of a millimetre, so the face collisions push.
TEST_CASE("cuda: a batch with face collisions equals single runs (Gauss-Seidel)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::gauss_seidel, 1, true);
}
TEST_CASE("cuda: a batch with face collisions equals single runs (Jacobi)", "[cuda][batch]") {
  require_batch_equals_singles(Solver::jacobi, 1, true);
}

// Face collisions on the GPU give the CPU's cloth (with Gauss-Seidel the
// ridge goes under it instead of through it); the fused path refuses them.
TEST_CASE("cuda: face collisions agree with the CPU", "[cuda]") {
  require_device();
  using namespace scenarios;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  SimParams p = with_solver(SimParams{}, solver);
  p.face_collisions = true;
  MatrixX3f cpu_x, gpu_x;
  const ThreadingResult cpu = ridge_through_cloth<Simulator<CpuBackend, Verlet, Lbvh>>(p, &cpu_x);
  const ThreadingResult gpu = ridge_through_cloth<GpuVerlet>(p, &gpu_x);
  REQUIRE(gpu.cloth_edges_through_body == cpu.cloth_edges_through_body);
  if (solver == Solver::gauss_seidel) REQUIRE(gpu.cloth_edges_through_body == 0);
  REQUIRE(gpu.max_inside == 0);
  const double cpu_gpu = (cpu_x - gpu_x).cwiseAbs().maxCoeff();
  WARN("solver " << solver_name(solver) << ": face collisions, largest CPU-GPU position difference " << cpu_gpu
                 << " m");
  REQUIRE(cpu_gpu <= 1e-5 * 0.4);  // the cloth is 0.4 m across
  REQUIRE_THROWS_WITH(ridge_through_cloth<GpuVerlet>(with_path(p, FramePath::fused)),
                      Catch::Contains("face_collisions runs on the multi-kernel path only"));
}

// A garment whose positions do not fit in a block's shared memory: a single
// garment's fused path (a cluster, positions in global memory) takes it; a
// batch asked to fuse it is an error, and otherwise runs pair by pair.
TEST_CASE("cuda: a garment too large for a block", "[cuda][fused]") {
  require_device();
  using namespace scenarios;
  const TriMesh sphere = make_sphere({0.f, 0.f, 0.f}, 0.3f, 24, 12);
  const TriMesh big = make_grid(160, 160, 1.0f, 1.0f, 0.31f);  // 25,921 vertices: 311 KB of positions
  GpuVerlet single(garment_of(big), body_of(sphere), with_path(SimParams{}, FramePath::fused));
  REQUIRE(single.frame_path() == FramePath::fused);
  GpuVerlet multi(garment_of(big), body_of(sphere), with_path(SimParams{}, FramePath::multi_kernel));
  for (int f = 1; f <= 10; ++f) {
    single.step(moved(sphere, {0.f, 0.002f * f, 0.f}));
    multi.step(moved(sphere, {0.f, 0.002f * f, 0.f}));
  }
  REQUIRE(single.feature_point_triangles() == multi.feature_point_triangles());
  REQUIRE((single.positions() - multi.positions()).cwiseAbs().maxCoeff() <= 1e-5);
  const BatchPair small = batch_pair(0);
  const std::vector<Garment> garments{small.garment, garment_of(big)};
  const std::vector<Body> bodies{small.body, body_of(sphere)};
  REQUIRE_THROWS_WITH(cuda::BatchSimulator<Verlet>(garments, bodies, with_path(SimParams{}, FramePath::fused)),
                      Catch::Contains("pair 1") && Catch::Contains("shared memory") && Catch::Contains("multi_kernel"));
  cuda::BatchSimulator<Verlet> batch(garments, bodies, SimParams{});
  REQUIRE_FALSE(batch.fused());
  batch.step({small.pose(1), moved(sphere, {0.f, 0.002f, 0.f})});
  REQUIRE(batch.measure(1).finite);
  // Both solvers keep one position a vertex in shared memory: 10,201
  // vertices (122 KB) fit a block, the 25,921 above do not.
  const std::vector<Garment> mid{garment_of(make_grid(100, 100, 1.0f, 1.0f, 0.31f))};
  const std::vector<Body> one_sphere{body_of(sphere)};
  REQUIRE(cuda::BatchSimulator<Verlet>(mid, one_sphere, SimParams{}).fused());
  REQUIRE(cuda::BatchSimulator<Verlet>(mid, one_sphere, jacobi_params()).fused());
  REQUIRE_THROWS_WITH(cuda::BatchSimulator<Verlet>({garment_of(big)}, one_sphere,
                                                   with_path(jacobi_params(), FramePath::fused)),
                      Catch::Contains("pair 0") && Catch::Contains("shared memory"));
}

// Skinned bodies in a batch: every pair's joints in one upload, each body
// skinned in its block; the same frames as single runs of step_skinned.
TEST_CASE("cuda: a batch of skinned bodies equals single runs", "[cuda][batch]") {
  require_device();
  using namespace scenarios;
  const Body body = skinned_box(8);
  const int pairs = 3, frames = 12;
  std::vector<Garment> garments;
  for (int k = 0; k < pairs; ++k) garments.push_back(garment_of(make_grid(12 + 4 * k, 12 + 4 * k, 0.3f, 0.3f, 0.21f)));
  const std::vector<Body> bodies(pairs, body);
  cuda::BatchSimulator<Verlet> batch(garments, bodies, batch_params());
  REQUIRE(batch.fused());
  REQUIRE(batch.garment_tables() == pairs);
  REQUIRE(batch.body_tables() == 1);  // one skin for the three
  std::vector<std::unique_ptr<GpuVerlet>> singles;
  for (int k = 0; k < pairs; ++k)
    singles.emplace_back(new GpuVerlet(garments[k], body, with_path(batch_params(), FramePath::multi_kernel)));
  for (int f = 1; f <= frames; ++f) {
    std::vector<std::vector<JointTransform>> joints;
    for (int k = 0; k < pairs; ++k) joints.push_back(box_pose(f * (k + 1)));
    batch.step_skinned(joints);
    for (int k = 0; k < pairs; ++k) {
      INFO("frame " << f << " pair " << k);
      singles[k]->step_skinned(joints[k]);
      REQUIRE(batch.feature_point_triangles(k) == singles[k]->feature_point_triangles());
      REQUIRE(batch.contact_triangles(k) == singles[k]->contact_triangles());
    }
  }
  for (int k = 0; k < pairs; ++k) require_close(batch.positions(k), singles[k]->positions());
  std::vector<std::vector<JointTransform>> wrong(pairs, box_pose(1));
  wrong[2].pop_back();
  REQUIRE_THROWS_WITH(batch.step_skinned(wrong), Catch::Contains("1 joint transforms for a skin of 2 joints"));
}

// Small enough for compute-sanitizer's racecheck: a single garment on the
// cluster path (the cloth kernel across the blocks of a cluster), 6 frames
// over every kind of frame, against the multi-kernel path.
TEST_CASE("cuda: a small fused single garment for racecheck", "[cuda][fused][racecheck]") {
  require_device();
  using namespace scenarios;
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  SimParams p = with_solver(batch_params(), solver);
  p.iterations = 5;
  const BatchPair s = batch_pair(0);
  GpuVerlet fused(s.garment, s.body, with_path(p, FramePath::fused));
  GpuVerlet multi(s.garment, s.body, with_path(p, FramePath::multi_kernel));
  REQUIRE(fused.frame_path() == FramePath::fused);
  REQUIRE(fused.cluster_blocks() >= 1);
  REQUIRE(fused.cluster_blocks() <= 16);
  REQUIRE(multi.cluster_blocks() == 0);
  for (int f = 1; f <= 6; ++f) {
    fused.step(s.pose(f));
    multi.step(s.pose(f));
    REQUIRE(fused.feature_point_triangles() == multi.feature_point_triangles());
    REQUIRE(fused.contact_triangles() == multi.contact_triangles());
  }
  require_close(fused.positions(), multi.positions());
}

// Sets an environment variable for a scope, then puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_)
      setenv(name_, old_.c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

// TRYON_CUDA_CLUSTER_BLOCKS caps the cluster path's size (a portable size,
// or one a tool handles); the frames match the multi-kernel path at any
// size, and a value outside 1 to 16 is an error naming it.
TEST_CASE("cuda: the cluster's size follows TRYON_CUDA_CLUSTER_BLOCKS", "[cuda][fused]") {
  require_device();
  using namespace scenarios;
  const BatchPair s = batch_pair(0);
  const SimParams p = batch_params();
  GpuVerlet multi(s.garment, s.body, with_path(p, FramePath::multi_kernel));
  std::vector<std::unique_ptr<GpuVerlet>> fused;
  for (const char* blocks : {"1", "2", "8"}) {
    ScopedEnv cap("TRYON_CUDA_CLUSTER_BLOCKS", blocks);
    fused.emplace_back(new GpuVerlet(s.garment, s.body, with_path(p, FramePath::fused)));
    REQUIRE(fused.back()->cluster_blocks() == std::atoi(blocks));
  }
  for (int f = 1; f <= 4; ++f) {
    multi.step(s.pose(f));
    for (auto& sim : fused) {
      INFO("frame " << f << ", " << sim->cluster_blocks() << " blocks");
      sim->step(s.pose(f));
      REQUIRE(sim->feature_point_triangles() == multi.feature_point_triangles());
      REQUIRE(sim->contact_triangles() == multi.contact_triangles());
    }
  }
  for (auto& sim : fused) require_close(sim->positions(), multi.positions());
  for (const char* bad : {"0", "17", "8x", "-2"}) {
    ScopedEnv cap("TRYON_CUDA_CLUSTER_BLOCKS", bad);
    REQUIRE_THROWS_WITH(GpuVerlet(s.garment, s.body, with_path(p, FramePath::fused)),
                        Catch::Contains(std::string("TRYON_CUDA_CLUSTER_BLOCKS=") + bad) &&
                            Catch::Contains("from 1 to 16"));
  }
  ScopedEnv none("TRYON_CUDA_CLUSTER_BLOCKS", "");  // empty: the default, up to 16
  REQUIRE(GpuVerlet(s.garment, s.body, with_path(p, FramePath::fused)).cluster_blocks() >= 1);
}

// Small enough for compute-sanitizer's racecheck: two skinned pairs, every
// phase of the batch kernel (skinning, both refits, both rebuilds, the cloth
// in shared memory) within 6 frames.
TEST_CASE("cuda: a small skinned batch for racecheck", "[cuda][batch][racecheck]") {
  require_device();
  using namespace scenarios;
  const Body body = skinned_box(4);
  const std::vector<Garment> garments{garment_of(make_grid(6, 6, 0.3f, 0.3f, 0.21f)),
                                      garment_of(make_grid(8, 8, 0.3f, 0.3f, 0.21f))};
  const std::vector<Body> bodies(2, body);
  const Solver solver = GENERATE(Solver::gauss_seidel, Solver::jacobi);
  INFO("solver " << solver_name(solver));
  SimParams p = with_solver(batch_params(), solver);
  p.iterations = 5;
  cuda::BatchSimulator<Verlet> batch(garments, bodies, p);
  REQUIRE(batch.fused());
  std::vector<std::unique_ptr<GpuVerlet>> singles;
  for (int k = 0; k < 2; ++k) singles.emplace_back(new GpuVerlet(garments[k], body, with_path(p, FramePath::multi_kernel)));
  for (int f = 1; f <= 6; ++f) {
    const std::vector<std::vector<JointTransform>> joints{box_pose(f), box_pose(2 * f)};
    batch.step_skinned(joints);
    for (int k = 0; k < 2; ++k) {
      singles[k]->step_skinned(joints[k]);
      REQUIRE(batch.contact_triangles(k) == singles[k]->contact_triangles());
    }
  }
  for (int k = 0; k < 2; ++k) require_close(batch.positions(k), singles[k]->positions());
}
