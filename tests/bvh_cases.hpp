// Inputs and brute-force oracles for the BVH tests, shared by the CPU and
// CUDA tests.
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include "tryon/bvh/batch_queries.hpp"
#include "tryon/procedural.hpp"

namespace bvh_cases {
using namespace tryon;

struct Soup {
  std::vector<Vec3> verts;
  std::vector<Tri> tris;
  std::vector<Aabb> boxes() const {
    std::vector<Aabb> b;
    for (const Tri& t : tris) b.push_back(triangle_aabb(verts[t.a], verts[t.b], verts[t.c]));
    return b;
  }
};

enum class Layout { random, clustered, duplicates };

// n triangles of size ~`size`: uniform in the unit cube, in a few tight
// clusters, or most of them on one of a handful of identical positions.
inline Soup make_soup(int n, Layout layout, unsigned seed, float size = 0.02f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  Soup s;
  std::vector<Vec3> centres = {{0.2f, 0.2f, 0.2f}, {0.8f, 0.3f, 0.5f}, {0.5f, 0.9f, 0.1f}};
  for (int i = 0; i < n; ++i) {
    Vec3 c{u(rng), u(rng), u(rng)};
    if (layout == Layout::clustered) c = centres[i % 3] + Vec3{u(rng), u(rng), u(rng)} * 0.01f;
    if (layout == Layout::duplicates && i % 10 != 0) c = centres[i % 3];
    const int base = static_cast<int>(s.verts.size());
    const bool exact = layout == Layout::duplicates && i % 10 != 0;
    for (int k = 0; k < 3; ++k)
      s.verts.push_back(c + (exact ? Vec3{0.01f * k, 0.005f * (k == 2), 0.f}
                                   : Vec3{u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f} * size));
    s.tris.push_back({base, base + 1, base + 2});
  }
  return s;
}

inline std::vector<Vec3> random_points(int n, unsigned seed, float lo = -0.1f, float hi = 1.1f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<Vec3> p(n);
  for (auto& v : p) v = {u(rng), u(rng), u(rng)};
  return p;
}

inline std::vector<Aabb> random_queries(int n, unsigned seed, float extent) {
  std::vector<Aabb> q;
  for (const Vec3& p : random_points(n, seed)) q.push_back({p, p + Vec3{extent, extent, extent}});
  return q;
}

// Oracles: brute force over the same per-element functions.
inline std::vector<Nearest> brute_nearest(const Soup& s, const std::vector<Vec3>& points, float radius) {
  const std::vector<Aabb> boxes = s.boxes();
  const BruteForceView bf{boxes.data(), static_cast<int>(boxes.size())};
  std::vector<Nearest> out(points.size());
  NearestTriangleQueries<BruteForceView> op{bf, s.verts.data(), s.tris.data(), points.data(), radius * radius,
                                            out.data()};
  for (std::size_t i = 0; i < points.size(); ++i) op(static_cast<int>(i));
  return out;
}

inline std::vector<std::vector<int>> brute_overlaps(const std::vector<Aabb>& boxes, const std::vector<Aabb>& queries) {
  std::vector<std::vector<int>> out(queries.size());
  for (std::size_t q = 0; q < queries.size(); ++q)
    for (std::size_t i = 0; i < boxes.size(); ++i)
      if (overlaps(boxes[i], queries[q])) out[q].push_back(static_cast<int>(i));
  return out;
}

// Sorted hit lists from the capacity-bounded buffers of OverlapQueries.
inline std::vector<std::vector<int>> sorted_hits(const std::vector<int>& counts, const std::vector<int>& hits,
                                                 int capacity) {
  std::vector<std::vector<int>> out(counts.size());
  for (std::size_t q = 0; q < counts.size(); ++q) {
    const int k = std::min(counts[q], capacity);
    out[q].assign(hits.begin() + q * capacity, hits.begin() + q * capacity + k);
    std::sort(out[q].begin(), out[q].end());
  }
  return out;
}

}  // namespace bvh_cases
