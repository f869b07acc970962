#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "thread_lanes.hpp"
#include "tree_checks.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"

using namespace tryon;
using namespace bvh_cases;
using thread_lanes::CountingLane;
using thread_lanes::ThreadLanes;

namespace {
struct CpuTree {
  CpuBackend be;
  Lbvh<CpuBackend> tree{be};
  std::vector<Aabb> boxes;
  void build(const std::vector<Aabb>& b) {
    boxes = b;
    tree.build(boxes.data(), static_cast<int>(boxes.size()));
  }
  void refit(const std::vector<Aabb>& b) {
    boxes = b;
    tree.refit(boxes.data(), static_cast<int>(boxes.size()));
  }
  void check() {
    const int n = static_cast<int>(boxes.size());
    check_tree(n, tree.leaf_prim().to_host(), tree.left().to_host(), tree.right().to_host(), tree.parent().to_host(),
               tree.boxes().to_host(), boxes);
    if (n > 1)
      check_node_records(n, tree.leaf_prim().to_host(), tree.left().to_host(), tree.right().to_host(),
                         tree.boxes().to_host(), boxes, tree.nodes().to_host());
  }
  std::vector<Nearest> nearest(const Soup& s, const std::vector<Vec3>& pts, float radius) {
    std::vector<Nearest> out(pts.size());
    be.for_each(pts.size(), NearestTriangleQueries<LbvhView>{tree.view(), s.verts.data(), s.tris.data(), pts.data(),
                                                              radius * radius, out.data()});
    return out;
  }
  std::vector<std::vector<int>> overlaps(const std::vector<Aabb>& q, int capacity, std::vector<int>& counts) {
    counts.assign(q.size(), 0);
    std::vector<int> hits(q.size() * capacity);
    be.for_each(q.size(), OverlapQueries<LbvhView>{tree.view(), q.data(), capacity, counts.data(), hits.data()});
    return sorted_hits(counts, hits, capacity);
  }
};

// Each point's nearest triangle, by G threads a query; *rounds: the rounds
// the queries took in all.
template <int G>
std::vector<Nearest> nearest_by_lanes(const LbvhView& tree, const Soup& s, const std::vector<Vec3>& pts, float radius,
                                      long* rounds) {
  std::vector<Nearest> out(pts.size(), Nearest{-2, 0.f});
  const NearestTriangleQueries<LbvhView> op{tree, s.verts.data(), s.tris.data(), pts.data(), radius * radius,
                                            out.data()};
  typename ThreadLanes<G>::Shared shared;
  std::vector<std::thread> lanes;
  for (int r = 0; r < G; ++r)
    lanes.emplace_back([&, r] {
      const ThreadLanes<G> me(shared, r);
      for (std::size_t i = 0; i < pts.size(); ++i) op(static_cast<int>(i), me);
    });
  for (std::thread& t : lanes) t.join();
  *rounds = shared.rounds;
  return out;
}

void require_same(const std::vector<Nearest>& a, const std::vector<Nearest>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("query " << i);
    REQUIRE(a[i].prim == b[i].prim);
    REQUIRE(a[i].distance2 == b[i].distance2);
  }
}
}  // namespace

TEST_CASE("cpu radix sort is a stable sort by key", "[backend]") {
  CpuBackend be;
  for (int n : {0, 1, 2, 1000, 100000}) {
    std::mt19937 rng(n);
    std::vector<std::uint32_t> keys(n), values(n);
    for (int i = 0; i < n; ++i) {
      keys[i] = rng() & 0x3fffffffu;
      if (i % 7 == 0 && i > 0) keys[i] = keys[i - 1];  // equal keys keep input order
      values[i] = i;
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ref;
    for (int i = 0; i < n; ++i) ref.push_back({keys[i], values[i]});
    std::stable_sort(ref.begin(), ref.end(), [](auto a, auto b) { return a.first < b.first; });
    be.sort_pairs(keys.data(), values.data(), n, 30);
    for (int i = 0; i < n; ++i) {
      REQUIRE(keys[i] == ref[i].first);
      REQUIRE(values[i] == ref[i].second);
    }
  }
}

TEST_CASE("cpu scan and reduce", "[backend]") {
  CpuBackend be;
  std::vector<int> in(100001);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<int>(i % 13);
  std::vector<int> out(in.size());
  be.exclusive_scan(in.data(), out.data(), in.size());
  long expect = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    REQUIRE(out[i] == expect);
    expect += in[i];
  }
  int sum = -1;
  be.reduce(in.data(), in.size(), 0, [](int a, int b) { return a + b; }, &sum);
  REQUIRE(sum == expect);
}

TEST_CASE("LBVH of 0, 1 and 2 primitives", "[bvh]") {
  CpuTree t;
  t.build({});
  REQUIRE(t.tree.size() == 0);
  Soup one = make_soup(1, Layout::random, 1);
  t.build(one.boxes());
  REQUIRE(t.tree.status().depth == 0);
  REQUIRE(t.tree.leaf_prim().to_host()[0] == 0u);
  const auto pts = random_points(50, 2);
  require_same(t.nearest(one, pts, 10.f), brute_nearest(one, pts, 10.f));
  Soup two = make_soup(2, Layout::random, 3);
  t.build(two.boxes());
  t.check();
  REQUIRE(t.tree.status().depth == 1);
  require_same(t.nearest(two, pts, 10.f), brute_nearest(two, pts, 10.f));
  // Two coincident primitives.
  Soup same = make_soup(1, Layout::random, 4);
  same.verts.insert(same.verts.end(), same.verts.begin(), same.verts.end());
  same.tris.push_back({3, 4, 5});
  t.build(same.boxes());
  t.check();
  require_same(t.nearest(same, pts, 10.f), brute_nearest(same, pts, 10.f));
}

TEST_CASE("LBVH queries equal brute force exactly, after build and refit", "[bvh]") {
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates}) {
    for (int n : {3, 17, 1000, 20000}) {
      INFO("layout " << static_cast<int>(layout) << " n " << n);
      const Soup s = make_soup(n, layout, 10 + n);
      CpuTree t;
      t.build(s.boxes());
      t.check();
      const auto pts = random_points(2000, 5);
      for (float radius : {0.05f, 0.3f, 1e9f}) require_same(t.nearest(s, pts, radius), brute_nearest(s, pts, radius));
      const auto queries = random_queries(500, 6, 0.05f);
      std::vector<int> counts;
      const int capacity = n;  // never overflows
      const auto hits = t.overlaps(queries, capacity, counts);
      const auto want = brute_overlaps(s.boxes(), queries);
      for (std::size_t q = 0; q < queries.size(); ++q) REQUIRE(hits[q] == want[q]);

      // Refit with the triangles moved: same topology, new boxes, same answers.
      Soup m = s;
      std::mt19937 rng(n);
      std::uniform_real_distribution<float> d(-0.05f, 0.05f);
      for (Vec3& v : m.verts) v += Vec3{d(rng), d(rng), d(rng)};
      const int depth = t.tree.status().depth;
      REQUIRE(depth >= 2);
      t.refit(m.boxes());
      t.check();
      REQUIRE(t.tree.status().depth == depth);  // a refit keeps the build's topology and depth
      require_same(t.nearest(m, pts, 0.3f), brute_nearest(m, pts, 0.3f));
      const auto hits2 = t.overlaps(queries, capacity, counts);
      const auto want2 = brute_overlaps(m.boxes(), queries);
      for (std::size_t q = 0; q < queries.size(); ++q) REQUIRE(hits2[q] == want2[q]);
    }
  }
}

// The lanes' query (a GPU backend's, tryon::cuda::set_query_lanes): the same
// answers as one thread's, in fewer rounds than one thread's steps.
TEST_CASE("nearest queries by a group of lanes equal one lane's exactly", "[bvh]") {
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates}) {
    INFO("layout " << static_cast<int>(layout));
    const Soup s = make_soup(5000, layout, 21);
    CpuTree t;
    t.build(s.boxes());
    const auto pts = random_points(60, 22);
    for (float radius : {0.05f, 0.3f, 1e9f}) {
      INFO("radius " << radius);
      const auto want = t.nearest(s, pts, radius);
      long steps = 0;  // one lane's rounds
      std::vector<Nearest> one(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i)
        one[i] = query_nearest(t.tree.view(), pts[i], radius * radius,
                               [&](int k) { return triangle_distance2(s.verts.data(), s.tris.data(), k, pts[i]); },
                               CountingLane{{}, &steps});
      require_same(one, want);
      long rounds4 = 0, rounds8 = 0;
      require_same(nearest_by_lanes<4>(t.tree.view(), s, pts, radius, &rounds4), want);
      require_same(nearest_by_lanes<8>(t.tree.view(), s, pts, radius, &rounds8), want);
      INFO("rounds of 1 lane " << steps << ", of 4 lanes " << rounds4 << ", of 8 " << rounds8);
      CHECK(rounds8 <= rounds4);
      CHECK(rounds4 < steps);
    }
  }
}

// The refit counters are not cleared between refits (each node's count
// keeps its parity): refits in a row, on alternating boxes, each give the
// same boxes and records as the first refit on those boxes.
TEST_CASE("refits in a row give the boxes of the same topology's first refit", "[bvh]") {
  const Soup s = make_soup(5000, Layout::random, 77);
  Soup m = s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> d(-0.05f, 0.05f);
  for (Vec3& v : m.verts) v += Vec3{d(rng), d(rng), d(rng)};
  CpuTree t;
  t.build(s.boxes());
  const auto built_boxes = t.tree.boxes().to_host();
  const auto built_nodes = t.tree.nodes().to_host();
  t.refit(m.boxes());
  const auto moved_boxes = t.tree.boxes().to_host();
  const auto moved_nodes = t.tree.nodes().to_host();
  REQUIRE(std::memcmp(built_boxes.data(), moved_boxes.data(), built_boxes.size() * sizeof(Aabb)) != 0);
  for (int r = 0; r < 7; ++r) {
    INFO("refit " << r);
    const bool moved = r % 2 == 1;
    t.refit(moved ? m.boxes() : s.boxes());
    t.check();
    const auto boxes = t.tree.boxes().to_host();
    const auto nodes = t.tree.nodes().to_host();
    const auto& want_boxes = moved ? moved_boxes : built_boxes;
    const auto& want_nodes = moved ? moved_nodes : built_nodes;
    REQUIRE(std::memcmp(boxes.data(), want_boxes.data(), boxes.size() * sizeof(Aabb)) == 0);
    REQUIRE(std::memcmp(nodes.data(), want_nodes.data(), nodes.size() * sizeof(LbvhNode)) == 0);
  }
}

TEST_CASE("LBVH depth stays bounded with many coincident centroids", "[bvh]") {
  // 100K identical boxes: only the index tie-break tells the keys apart.
  std::vector<Aabb> boxes(100000, Aabb{{0.5f, 0.5f, 0.5f}, {0.6f, 0.6f, 0.6f}});
  CpuTree t;
  t.build(boxes);
  t.check();
  const int depth = t.tree.status().depth;
  INFO("depth " << depth);
  REQUIRE(depth <= 18);  // a balanced tree over the index bits: ceil(log2(100000)) = 17
  REQUIRE(depth + 1 <= kBvhStackSize);
  std::vector<int> counts;
  const auto hits = t.overlaps({Aabb{{0.55f, 0.55f, 0.55f}, {0.55f, 0.55f, 0.55f}}}, 100000, counts);
  REQUIRE(counts[0] == 100000);
}

TEST_CASE("a full query buffer reports overflow instead of dropping hits silently", "[bvh]") {
  const Soup s = make_soup(2000, Layout::clustered, 9);
  CpuTree t;
  t.build(s.boxes());
  const std::vector<Aabb> q = {Aabb{{0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}}};
  std::vector<int> counts;
  const auto hits = t.overlaps(q, 16, counts);
  REQUIRE(counts[0] == 2000);  // the true count, beyond the capacity
  REQUIRE(hits[0].size() == 16);
}

TEST_CASE("NaN or Inf in the boxes is a clear error", "[bvh]") {
  Soup s = make_soup(100, Layout::random, 11);
  std::vector<Aabb> boxes = s.boxes();
  boxes[42].lo.y = std::nanf("");
  CpuTree t;
  REQUIRE_THROWS_WITH(t.build(boxes), Catch::Contains("NaN or Inf"));
  boxes[42] = s.boxes()[42];
  boxes[7].hi.x = INFINITY;
  REQUIRE_THROWS_AS(t.build(boxes), InputError);
  t.build(s.boxes());
  REQUIRE_THROWS_WITH(t.refit(std::vector<Aabb>(99)), Catch::Contains("differs"));
}

TEST_CASE("degenerate triangles give a valid tree", "[bvh]") {
  Soup s = make_soup(500, Layout::random, 12);
  for (std::size_t t = 0; t < s.tris.size(); t += 3) s.verts[s.tris[t].b] = s.verts[s.tris[t].a];
  CpuTree t;
  t.build(s.boxes());
  t.check();
  const auto pts = random_points(500, 13);
  require_same(t.nearest(s, pts, 0.2f), brute_nearest(s, pts, 0.2f));
}
