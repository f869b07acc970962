#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "segment_sums.hpp"
#include "thread_lanes.hpp"
#include "tree_checks.hpp"
#include "tryon/backends/cpu.hpp"
#include "tryon/bvh/lbvh.hpp"
#include "tryon/cloth/kernels.hpp"

using namespace tryon;
using namespace bvh_cases;
using thread_lanes::CountingLane;
using thread_lanes::run_on_lanes;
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
  *rounds = run_on_lanes<G>([&](const ThreadLanes<G>& me) {
    for (std::size_t i = 0; i < pts.size(); ++i) op(static_cast<int>(i), me);
  });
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

TEST_CASE("cpu radix sort of 64-bit keys is a stable sort by key", "[backend]") {
  CpuBackend be;
  for (int n : {0, 1, 2, 1000, 100000}) {
    std::mt19937_64 rng(n);
    std::vector<std::uint64_t> keys(n);
    std::vector<std::uint32_t> values(n);
    for (int i = 0; i < n; ++i) {
      // A tree's index above a 30-bit code, as Lbvh::BatchBuild sorts them.
      keys[i] = ((rng() % 37) << 30) | (rng() & 0x3fffffffu);
      if (i % 7 == 0 && i > 0) keys[i] = keys[i - 1];  // equal keys keep input order
      values[i] = static_cast<std::uint32_t>(i);
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> ref;
    for (int i = 0; i < n; ++i) ref.push_back({keys[i], values[i]});
    std::stable_sort(ref.begin(), ref.end(), [](auto a, auto b) { return a.first < b.first; });
    be.sort_pairs(keys.data(), values.data(), n, 36);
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

TEST_CASE("cpu reduce_segments", "[backend]") {
  CpuBackend be;
  const std::vector<int> offsets = segment_sums::offsets();
  const int segments = static_cast<int>(offsets.size()) - 1;
  std::vector<std::int64_t> out(segments, -1);
  be.reduce_segments(offsets.data(), segments, 70000, segment_sums::Value{}, std::int64_t{0}, segment_sums::Add{},
                     out.data());
  REQUIRE(out == segment_sums::expected());
  REQUIRE(out[0] == 0);  // the empty segment: init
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

TEST_CASE("trees built as a batch equal trees built one by one", "[bvh]") {
  check_batch_build<CpuBackend>({700, 0, 1, 2, 3, 5000, 1, 2500, 64, 65});
}

TEST_CASE("a batch build rejects mismatched inputs", "[bvh]") {
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  std::vector<Aabb> boxes(4, Aabb{{0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}});
  using Batch = Lbvh<CpuBackend>::BatchBuild;
  REQUIRE_THROWS_WITH(Batch(be, {&tree}, {boxes.data()}, {4, 4}),
                      Catch::Contains("1 trees, 1 box arrays and 2 counts"));
  REQUIRE_THROWS_WITH(Batch(be, {&tree}, {boxes.data()}, {-1}), Catch::Contains("negative primitive count"));
  REQUIRE_THROWS_WITH(Batch(be, {nullptr}, {boxes.data()}, {4}), Catch::Contains("null or on another backend"));
  CpuBackend other;
  Lbvh<CpuBackend> elsewhere(other);
  REQUIRE_THROWS_WITH(Batch(be, {&elsewhere}, {boxes.data()}, {4}), Catch::Contains("null or on another backend"));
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

// The lanes' overlap query: every overlap visited once, by one lane, and a
// visit that says stop ends the query for every lane in its round.
template <int G>
void require_lanes_overlaps(const LbvhView& tree, const std::vector<Aabb>& queries,
                            const std::vector<std::vector<int>>& want) {
  INFO(G << " lanes");
  std::vector<std::vector<int>> seen(queries.size() * G);  // per query and lane
  std::vector<int> stop_visits(queries.size() * G, 0);  // per query and lane
  run_on_lanes<G>([&](const ThreadLanes<G>& me) {
    const std::size_t r = static_cast<std::size_t>(me.rank());
    for (std::size_t q = 0; q < queries.size(); ++q) {
      query_overlap(tree, queries[q], [&](int prim) { return seen[q * G + r].push_back(prim), true; }, me);
      query_overlap(tree, queries[q], [&](int) { return ++stop_visits[q * G + r], false; }, me);
    }
  });
  for (std::size_t q = 0; q < queries.size(); ++q) {
    INFO("query " << q);
    std::vector<int> got;
    for (int r = 0; r < G; ++r) got.insert(got.end(), seen[q * G + r].begin(), seen[q * G + r].end());
    std::sort(got.begin(), got.end());
    REQUIRE(got == want[q]);  // sorted, so a prim visited twice would show
    // Every visit says stop: the first round that reaches a leaf is the
    // last, with one visit on each lane at most.
    int stops = 0;
    for (int r = 0; r < G; ++r) stops += stop_visits[q * G + r];
    REQUIRE((stops >= 1 && stops <= G));
  }
}

TEST_CASE("overlap queries by a group of lanes visit each overlap once", "[bvh]") {
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates}) {
    INFO("layout " << static_cast<int>(layout));
    const Soup s = make_soup(3000, layout, 31);
    CpuTree t;
    t.build(s.boxes());
    // Boxes around triangles: every query has overlaps, in any layout.
    std::vector<Aabb> queries;
    for (int q = 0; q < 40; ++q) {
      const Tri& f = s.tris[(q * 7919) % s.tris.size()];
      queries.push_back(inflate(triangle_aabb(s.verts[f.a], s.verts[f.b], s.verts[f.c]), 0.05f));
    }
    const auto want = brute_overlaps(s.boxes(), queries);
    std::size_t total = 0;
    for (const auto& w : want) total += w.size();
    REQUIRE(total > 4 * queries.size());  // queries that reach many leaves, which the lanes share
    require_lanes_overlaps<4>(t.tree.view(), queries, want);
    require_lanes_overlaps<8>(t.tree.view(), queries, want);
  }
}

// The feature points by a group of lanes (each lane's own best of the
// prisms it visits, then the lanes' best): the same hits and positions,
// bit for bit, as one lane's, also where several prisms hold a point.
TEST_CASE("feature points by a group of lanes equal one lane's exactly", "[bvh]") {
  for (Layout layout : {Layout::random, Layout::clustered}) {
    INFO("layout " << static_cast<int>(layout));
    const Soup before = make_soup(2000, layout, 41, 0.05f);
    // Each triangle of the soup (its own three corners) moves 3 cm along its
    // normal; a point in front of every eighth sweeps into its prism. (The
    // host lanes' lockstep is slow: a few hundred points.)
    Soup after = before;
    std::vector<Vec3> points = random_points(100, 42);
    for (std::size_t t = 0; t < before.tris.size(); ++t) {
      const Tri& f = before.tris[t];
      const Vec3 n = triangle_normal(before.verts[f.a], before.verts[f.b], before.verts[f.c]);
      for (int v : {f.a, f.b, f.c}) after.verts[v] = before.verts[v] + n * 0.03f;
      if (t % 8 == 0)
        points.push_back((before.verts[f.a] + before.verts[f.b] + before.verts[f.c]) * (1.f / 3.f) + n * 0.01f);
    }
    std::vector<Aabb> swept(before.tris.size());
    CpuBackend be;
    be.for_each(swept.size(), SweptBoxes{before.verts.data(), after.verts.data(), before.tris.data(), 0.005f, swept.data()});
    CpuTree t;
    t.build(swept);
    const int n = static_cast<int>(points.size());
    const std::vector<float> inv_mass(n, 1.f);
    struct Run {
      std::vector<Vec3> x, x_prev;
      std::vector<int> hit;
    };
    const auto features = [&](Run& r) {
      r.hit.assign(n, -2);
      return FeaturePoints<LbvhView>{r.x.data(),          r.x_prev.data(),    inv_mass.data(), before.verts.data(),
                                     after.verts.data(), before.tris.data(), t.tree.view(),   0.005f,
                                     r.hit.data()};
    };
    Run one{points, points, {}};
    const FeaturePoints<LbvhView> op1 = features(one);
    for (int i = 0; i < n; ++i) op1(i);
    int hits = 0;
    for (int h : one.hit) hits += h >= 0;
    INFO(hits << " of " << n << " points hit");
    REQUIRE(hits > n / 2);
    Run many{points, points, {}};
    const FeaturePoints<LbvhView> op8 = features(many);
    run_on_lanes<8>([&](const ThreadLanes<8>& me) {
      for (int i = 0; i < n; ++i) op8(i, me);
    });
    REQUIRE(many.hit == one.hit);
    REQUIRE(std::memcmp(many.x.data(), one.x.data(), n * sizeof(Vec3)) == 0);
    REQUIRE(std::memcmp(many.x_prev.data(), one.x_prev.data(), n * sizeof(Vec3)) == 0);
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

// The build's chunks, in the leaves' order (the build lists them in none).
std::vector<IndexRange> listed_chunks(const Lbvh<CpuBackend>& tree) {
  const int count = tree.chunk_count().to_host()[0];
  const auto listed = tree.chunks().to_host();
  REQUIRE(count >= 0);
  REQUIRE(count <= static_cast<int>(listed.size()));
  std::vector<IndexRange> chunks(listed.begin(), listed.begin() + count);
  std::sort(chunks.begin(), chunks.end(), [](IndexRange a, IndexRange b) { return a.begin < b.begin; });
  return chunks;
}

// A GPU block's share of a refit (CudaBackend::for_each on RefitBoxes),
// on the host: chunk [begin, end) of the leaves with its zeroed slots.
struct HostChunk {
  static constexpr bool has_slots = true;
  int begin, end;
  lbvh_detail::RefitBoxes::ChunkSlot* slots;
  long* slot_uses;  // counts the walk's steps in the chunk
  bool holds(int lo, int hi) const { return lo >= begin && hi < end; }
  lbvh_detail::RefitBoxes::ChunkSlot& slot(int element) const {
    ++*slot_uses;
    REQUIRE((element >= begin && element < end));
    return slots[element - begin];
  }
};

// The refit in the tree's chunks (the subtrees of at most
// kRefitChunkLeaves leaves that the build lists), or in fixed windows of
// `window` leaves (0: the tree's chunks): each chunk's leaves walked one
// after another in a shuffled order (a walk that arrives first at a node
// stops there, as a thread does), the chunks in a shuffled order too.
// Returns the walks' steps through slots.
long refit_in_chunks(Lbvh<CpuBackend>& tree, CpuBackend& be, const std::vector<Aabb>& boxes, int window,
                     unsigned seed) {
  const int n = static_cast<int>(boxes.size());
  std::vector<IndexRange> chunks;
  if (window == 0) {
    chunks = listed_chunks(tree);
  } else {
    for (int b = 0; b < n; b += window) chunks.push_back({b, std::min(b + window, n)});
  }
  const LbvhRefit program = tree.refit_program(boxes.data());
  REQUIRE(program.boxes.chunked());
  be.for_each(program.status_entries, program.clear_status);
  std::mt19937 rng(seed);
  std::shuffle(chunks.begin(), chunks.end(), rng);
  long slot_uses = 0;
  for (const IndexRange& c : chunks) {
    std::vector<lbvh_detail::RefitBoxes::ChunkSlot> slots(c.end - c.begin);
    for (auto& slot : slots) slot = {0u};
    std::vector<int> leaves;
    for (int i = c.begin; i < c.end; ++i) leaves.push_back(i);
    std::shuffle(leaves.begin(), leaves.end(), rng);
    for (int i : leaves) program.boxes(i, HostChunk{c.begin, c.end, slots.data(), &slot_uses});
  }
  return slot_uses;
}

// The build's chunks: they cover the leaves once, each is a whole subtree
// of at most kRefitChunkLeaves leaves, and each such subtree's parent has
// more (the largest such subtrees). A lone leaf has none, and its refit
// runs the plain walk.
void check_chunks(Lbvh<CpuBackend>& tree, int n) {
  const std::vector<IndexRange> chunks = listed_chunks(tree);
  std::vector<Aabb> boxes(n, Aabb{{0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}});
  if (n == 1) {
    REQUIRE(chunks.empty());
    REQUIRE_FALSE(tree.refit_program(boxes.data()).boxes.chunked());
    return;
  }
  REQUIRE(tree.refit_program(boxes.data()).boxes.chunked());
  REQUIRE_FALSE(tree.refit_program(boxes.data(), true).boxes.chunked());  // a build's, with heights
  REQUIRE_FALSE(chunks.empty());
  REQUIRE(chunks.front().begin == 0);
  REQUIRE(chunks.back().end == n);
  for (std::size_t c = 1; c < chunks.size(); ++c) REQUIRE(chunks[c].begin == chunks[c - 1].end);
  const auto left = tree.left().to_host(), right = tree.right().to_host(), parent = tree.parent().to_host();
  // Each node's leaf range: nodes listed from the root down, then ranges
  // from the list's end up.
  const int leaf0 = n - 1;
  std::vector<int> lo(2 * n - 1), hi(2 * n - 1), order{0};
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] < leaf0) {
      order.push_back(left[order[k]]);
      order.push_back(right[order[k]]);
    }
  for (std::size_t k = order.size(); k-- > 0;) {
    const int v = order[k];
    if (v >= leaf0) lo[v] = hi[v] = v - leaf0;
    else lo[v] = lo[left[v]], hi[v] = hi[right[v]];
  }
  const auto size = [&](int v) { return hi[v] - lo[v] + 1; };
  for (const IndexRange& c : chunks) {
    INFO("chunk [" << c.begin << ", " << c.end << ") of " << chunks.size());
    REQUIRE(c.begin < c.end);
    // The subtree: the highest ancestor of its first leaf that starts there
    // and ends no later than the chunk.
    int v = leaf0 + c.begin;
    while (parent[v] >= 0 && lo[parent[v]] == c.begin && hi[parent[v]] < c.end) v = parent[v];
    REQUIRE(hi[v] == c.end - 1);
    REQUIRE(size(v) <= lbvh_detail::kRefitChunkLeaves);
    if (parent[v] >= 0) REQUIRE(size(parent[v]) > lbvh_detail::kRefitChunkLeaves);
  }
}

// The GPU's refit keeps a node's count and box in its block while all of
// the node's leaves are the block's: the same boxes and records, bit for
// bit, as the plain refit, and the two kinds in any order in a row.
TEST_CASE("a refit in chunks of leaves equals the plain refit", "[bvh]") {
  for (int n : {1, 2, 700, 5000}) {
    const Soup one = make_soup(n, Layout::random, 50);
    CpuTree t;
    t.build(one.boxes());
    check_chunks(t.tree, n);
  }
  for (Layout layout : {Layout::random, Layout::clustered, Layout::duplicates}) {
    INFO("layout " << static_cast<int>(layout));
    const Soup s = make_soup(5000, layout, 51);
    Soup m = s;
    std::mt19937 rng(52);
    std::uniform_real_distribution<float> d(-0.05f, 0.05f);
    for (Vec3& v : m.verts) v += Vec3{d(rng), d(rng), d(rng)};
    CpuTree t;
    t.build(s.boxes());
    t.refit(m.boxes());
    const auto want_boxes = t.tree.boxes().to_host();
    const auto want_nodes = t.tree.nodes().to_host();
    t.refit(s.boxes());
    check_chunks(t.tree, 5000);
    for (int chunk : {0, 1, 64, 1000, 8192}) {
      INFO("windows of " << chunk << " leaves (0: the tree's chunks)");
      for (int r = 0; r < 3; ++r) {  // chunks, plain, chunks: the counters' parity holds across both
        t.boxes = m.boxes();
        if (r == 1) {
          t.refit(t.boxes);
        } else {
          const long in_chunk = refit_in_chunks(t.tree, t.be, t.boxes, chunk, 53 + r);
          if (chunk == 1) REQUIRE(in_chunk == 0);  // no node has a single leaf
          else REQUIRE(in_chunk > 0);
        }
        t.check();
        const auto boxes = t.tree.boxes().to_host();
        const auto nodes = t.tree.nodes().to_host();
        REQUIRE(std::memcmp(boxes.data(), want_boxes.data(), boxes.size() * sizeof(Aabb)) == 0);
        REQUIRE(std::memcmp(nodes.data(), want_nodes.data(), nodes.size() * sizeof(LbvhNode)) == 0);
        t.refit(s.boxes());  // other boxes between, so that each refit has something to change
      }
    }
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
