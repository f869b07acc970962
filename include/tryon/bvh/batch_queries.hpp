// Batched queries as per-element functions: one thread per query point or
// box, over any BVH view. Tests and benchmarks run them on every backend.
#pragma once

#include "tryon/bvh/bvh_view.hpp"

namespace tryon {

TRYON_INLINE float triangle_distance2(const Vec3* verts, const Tri* tris, int t, Vec3 p) {
  const Tri f = tris[t];
  return length_squared(p - closest_point_on_triangle(p, verts[f.a], verts[f.b], verts[f.c]).point);
}

template <class View>
struct NearestTriangleQueries {
  View bvh;
  const Vec3* verts;
  const Tri* tris;
  const Vec3* points;
  float max_distance2;
  Nearest* out;
  static constexpr bool uses_lanes = true;  // a backend may answer a query with several threads
  template <class Lanes>
  TRYON_HD void operator()(int i, const Lanes& lanes) const {
    const Vec3 p = points[i];
    const Nearest n =
        query_nearest(bvh, p, max_distance2, [&](int t) { return triangle_distance2(verts, tris, t, p); }, lanes);
    if (lanes.rank() == 0) out[i] = n;
  }
  TRYON_HD void operator()(int i) const { (*this)(i, OneLane{}); }
};

// Writes up to `capacity` hits per query into hits[i*capacity ...] and the
// true count into counts[i]; counts[i] > capacity marks an overflow.
template <class View>
struct OverlapQueries {
  View bvh;
  const Aabb* queries;
  int capacity;
  int* counts;
  int* hits;
  TRYON_HD void operator()(int i) const {
    counts[i] = collect_overlaps(bvh, queries[i], hits + static_cast<long long>(i) * capacity, capacity);
  }
};

}  // namespace tryon
