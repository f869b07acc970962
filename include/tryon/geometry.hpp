// Geometric kernels: boxes, Morton codes, point-triangle distance, normals and
// the swept-prism test of the feature points. Each is a pure host/device function.
#pragma once

#include <cfloat>
#include <cstdint>

#include "tryon/math.hpp"

namespace tryon {

// ---------------------------------------------------------------- AABB
struct Aabb {
  Vec3 lo, hi;
};

// An empty box: the identity of merge(). Invalid primitives become empty boxes.
TRYON_INLINE Aabb empty_aabb() { return {{FLT_MAX, FLT_MAX, FLT_MAX}, {-FLT_MAX, -FLT_MAX, -FLT_MAX}}; }
TRYON_INLINE bool is_empty(const Aabb& b) { return b.lo.x > b.hi.x || b.lo.y > b.hi.y || b.lo.z > b.hi.z; }
TRYON_INLINE Aabb merge(const Aabb& a, const Aabb& b) { return {min3(a.lo, b.lo), max3(a.hi, b.hi)}; }
TRYON_INLINE Aabb merge(const Aabb& a, Vec3 p) { return {min3(a.lo, p), max3(a.hi, p)}; }
TRYON_INLINE Aabb inflate(const Aabb& a, float r) { return {a.lo - Vec3{r, r, r}, a.hi + Vec3{r, r, r}}; }
TRYON_INLINE Vec3 centroid(const Aabb& a) { return (a.lo + a.hi) * 0.5f; }
TRYON_INLINE bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
         a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
}
TRYON_INLINE bool contains(const Aabb& outer, const Aabb& inner) {
  return outer.lo.x <= inner.lo.x && outer.lo.y <= inner.lo.y && outer.lo.z <= inner.lo.z &&
         outer.hi.x >= inner.hi.x && outer.hi.y >= inner.hi.y && outer.hi.z >= inner.hi.z;
}
// Squared distance from a point to a box (0 inside).
// (Plain comparisons: on the host fmaxf is a library call, and this is the
// inner loop of every traversal.)
TRYON_INLINE float distance_squared(const Aabb& b, Vec3 p) {
  auto gap = [](float lo, float hi, float v) {
    const float below = lo - v, above = v - hi;
    return below > 0.f ? below : (above > 0.f ? above : 0.f);
  };
  const float dx = gap(b.lo.x, b.hi.x, p.x), dy = gap(b.lo.y, b.hi.y, p.y), dz = gap(b.lo.z, b.hi.z, p.z);
  return dx * dx + dy * dy + dz * dz;
}
TRYON_INLINE Aabb triangle_aabb(Vec3 a, Vec3 b, Vec3 c) { return merge(merge(Aabb{a, a}, b), c); }
// Box of the volume a triangle sweeps from pose k-1 (a0,b0,c0) to pose k (a1,b1,c1):
// the triangle moves linearly per vertex, so the hull of the six corners bounds it.
TRYON_INLINE Aabb swept_triangle_aabb(Vec3 a0, Vec3 b0, Vec3 c0, Vec3 a1, Vec3 b1, Vec3 c1) {
  return merge(triangle_aabb(a0, b0, c0), triangle_aabb(a1, b1, c1));
}

// ---------------------------------------------------------------- Morton codes
// Spreads the low 10 bits of v so that two zero bits separate each.
TRYON_INLINE std::uint32_t spread_bits_10(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000FFu;
  v = (v | (v << 8)) & 0x0300F00Fu;
  v = (v | (v << 4)) & 0x030C30C3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}
// Spreads the low 21 bits of v likewise into 63 bits.
TRYON_INLINE std::uint64_t spread_bits_21(std::uint64_t v) {
  v &= 0x1fffffull;
  v = (v | (v << 32)) & 0x1f00000000ffffull;
  v = (v | (v << 16)) & 0x1f0000ff0000ffull;
  v = (v | (v << 8)) & 0x100f00f00f00f00full;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}
// Quantizes t in [0,1] to [0, cells-1]; NaN and out-of-range values are clamped.
TRYON_INLINE std::uint32_t quantize(float t, float cells) {
  const float q = fminf(fmaxf(t * cells, 0.f), cells - 1.f);
  return static_cast<std::uint32_t>(q);
}
// p in the unit cube (normalised by the scene box) to a 30-bit code.
TRYON_INLINE std::uint32_t morton30(Vec3 unit) {
  return (spread_bits_10(quantize(unit.x, 1024.f)) << 2) | (spread_bits_10(quantize(unit.y, 1024.f)) << 1) |
         spread_bits_10(quantize(unit.z, 1024.f));
}
// p in the unit cube to a 63-bit code.
TRYON_INLINE std::uint64_t morton63(Vec3 unit) {
  return (spread_bits_21(quantize(unit.x, 2097152.f)) << 2) | (spread_bits_21(quantize(unit.y, 2097152.f)) << 1) |
         spread_bits_21(quantize(unit.z, 2097152.f));
}
// Maps p into the unit cube of box (a flat axis maps to 0).
TRYON_INLINE Vec3 to_unit_cube(const Aabb& box, Vec3 p) {
  const Vec3 e = box.hi - box.lo;
  return {e.x > 0.f ? (p.x - box.lo.x) / e.x : 0.f, e.y > 0.f ? (p.y - box.lo.y) / e.y : 0.f,
          e.z > 0.f ? (p.z - box.lo.z) / e.z : 0.f};
}

// ---------------------------------------------------------------- triangles
// Which part of the triangle the closest point lies on; picks the pseudo-normal.
enum class TriangleFeature : int { face = 0, vertex_a, vertex_b, vertex_c, edge_ab, edge_bc, edge_ca };

struct ClosestPoint {
  Vec3 point;
  float u, v, w;  // barycentric weights of a, b, c
  TriangleFeature feature;
};

TRYON_INLINE ClosestPoint closest_on_segment(Vec3 p, Vec3 a, Vec3 b, TriangleFeature edge, TriangleFeature at_a,
                                             TriangleFeature at_b) {
  const Vec3 ab = b - a;
  const float len2 = length_squared(ab);
  const float t = len2 > 0.f ? clamp01(dot(p - a, ab) / len2) : 0.f;
  const TriangleFeature f = t <= 0.f ? at_a : (t >= 1.f ? at_b : edge);
  return {a + ab * t, 1.f - t, t, 0.f, f};
}

// Closest point on triangle abc to p, after Ericson's Voronoi-region walk.
// A degenerate (zero-area) triangle falls back to the closest of its edges, so
// the result is never NaN for finite input.
TRYON_INLINE ClosestPoint closest_point_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  using F = TriangleFeature;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Vec3 n = cross(ab, ac);
  const float scale = max_f(length_squared(ab), length_squared(ac));
  if (!(length_squared(n) > 1e-12f * scale * scale)) {
    // Degenerate: the best of the three edges, weights mapped back to a, b, c.
    ClosestPoint best = closest_on_segment(p, a, b, F::edge_ab, F::vertex_a, F::vertex_b);
    ClosestPoint e = closest_on_segment(p, b, c, F::edge_bc, F::vertex_b, F::vertex_c);
    if (length_squared(p - e.point) < length_squared(p - best.point)) best = {e.point, 0.f, e.u, e.v, e.feature};
    e = closest_on_segment(p, c, a, F::edge_ca, F::vertex_c, F::vertex_a);
    if (length_squared(p - e.point) < length_squared(p - best.point)) best = {e.point, e.v, 0.f, e.u, e.feature};
    return best;
  }
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.f && d2 <= 0.f) return {a, 1.f, 0.f, 0.f, F::vertex_a};
  const Vec3 bp = p - b;
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.f && d4 <= d3) return {b, 0.f, 1.f, 0.f, F::vertex_b};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.f && d1 >= 0.f && d3 <= 0.f) {
    const float t = d1 / (d1 - d3);
    return {a + ab * t, 1.f - t, t, 0.f, F::edge_ab};
  }
  const Vec3 cp = p - c;
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.f && d5 <= d6) return {c, 0.f, 0.f, 1.f, F::vertex_c};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.f && d2 >= 0.f && d6 <= 0.f) {
    const float t = d2 / (d2 - d6);
    return {a + ac * t, 1.f - t, 0.f, t, F::edge_ca};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.f && (d4 - d3) >= 0.f && (d5 - d6) >= 0.f) {
    const float t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + (c - b) * t, 0.f, 1.f - t, t, F::edge_bc};
  }
  const float denom = 1.f / (va + vb + vc);
  const float v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, 1.f - v - w, v, w, F::face};
}

// Unit normal of abc (counter-clockwise front); zero for a degenerate triangle.
TRYON_INLINE Vec3 triangle_normal(Vec3 a, Vec3 b, Vec3 c) { return normalize_or_zero(cross(b - a, c - a)); }

// Interior angle of a triangle at corner `at`, between the edges to p and q.
TRYON_INLINE float corner_angle(Vec3 at, Vec3 p, Vec3 q) {
  const Vec3 e1 = normalize_or_zero(p - at), e2 = normalize_or_zero(q - at);
  return acosf(fminf(fmaxf(dot(e1, e2), -1.f), 1.f));
}

// Barycentric weights of p projected along the normal onto the plane of abc
// (Eq. 1 of the method). Returns false for a degenerate triangle.
TRYON_INLINE bool project_barycentric(Vec3 p, Vec3 a, Vec3 b, Vec3 c, float& u, float& v, float& w) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d00 = dot(ab, ab), d01 = dot(ab, ac), d11 = dot(ac, ac);
  const float d20 = dot(ap, ab), d21 = dot(ap, ac);
  const float det = d00 * d11 - d01 * d01;
  if (!(det > 1e-12f * d00 * d11)) return false;
  v = (d11 * d20 - d01 * d21) / det;
  w = (d00 * d21 - d01 * d20) / det;
  u = 1.f - v - w;
  return true;
}

// Whether p lies in the prism that triangle T sweeps from pose k-1 (a0,b0,c0) to
// pose k (a1,b1,c1), thickened by `thickness`: p was not behind the old surface,
// it is closer than `thickness` in front of (or behind) the new one, and its
// projection falls inside the triangle at either pose. `signed_distance_prev`
// returns p's height above the old triangle's plane, which ranks candidates.
TRYON_INLINE bool in_swept_prism(Vec3 p, Vec3 a0, Vec3 b0, Vec3 c0, Vec3 a1, Vec3 b1, Vec3 c1, float thickness,
                                 float& signed_distance_prev) {
  const Vec3 n0 = triangle_normal(a0, b0, c0), n1 = triangle_normal(a1, b1, c1);
  if (length_squared(n0) == 0.f || length_squared(n1) == 0.f) return false;
  const float h0 = dot(p - a0, n0), h1 = dot(p - a1, n1);
  // Points deeper than the sweep behind the old surface belong to the body's far side.
  const float sweep = sqrtf(fmaxf(fmaxf(length_squared(a1 - a0), length_squared(b1 - b0)), length_squared(c1 - c0)));
  // h1 < h0: the surface came towards p, so a resting contact is no hit.
  if (h0 < -thickness || h1 >= thickness || h1 < -(sweep + thickness) || !(h1 < h0)) return false;
  const float tol = 1e-4f;
  float u, v, w;
  if (!project_barycentric(p, a0, b0, c0, u, v, w) || u < -tol || v < -tol || w < -tol) {
    if (!project_barycentric(p, a1, b1, c1, u, v, w) || u < -tol || v < -tol || w < -tol) return false;
  }
  signed_distance_prev = h0;
  return true;
}

}  // namespace tryon
