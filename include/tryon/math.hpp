// Small vector math shared by host and device code.
#pragma once

#include <cmath>

#include "tryon/config.hpp"

namespace tryon {

struct Vec3 {
  float x, y, z;
};

TRYON_INLINE Vec3 make_vec3(float x, float y, float z) { return Vec3{x, y, z}; }
TRYON_INLINE Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
TRYON_INLINE Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
TRYON_INLINE Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
TRYON_INLINE Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
TRYON_INLINE Vec3 operator*(float s, Vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
TRYON_INLINE Vec3& operator+=(Vec3& a, Vec3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
TRYON_INLINE Vec3& operator-=(Vec3& a, Vec3 b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
TRYON_INLINE bool operator==(Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
TRYON_INLINE float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
TRYON_INLINE Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
TRYON_INLINE float length_squared(Vec3 a) { return dot(a, a); }
TRYON_INLINE float length(Vec3 a) { return sqrtf(dot(a, a)); }
// Returns the zero vector for a zero input instead of NaN.
TRYON_INLINE Vec3 normalize_or_zero(Vec3 a) {
  const float l = length(a);
  return l > 0.f ? a * (1.f / l) : Vec3{0.f, 0.f, 0.f};
}
// Minimum and maximum by comparison, for hot paths on finite values (the
// host's fminf/fmaxf are library calls because of their NaN rules).
TRYON_INLINE float min_f(float a, float b) { return b < a ? b : a; }
TRYON_INLINE float max_f(float a, float b) { return b > a ? b : a; }
TRYON_INLINE float clamp01(float v) { return min_f(max_f(v, 0.f), 1.f); }
// Per-axis minimum and maximum (boxes). NaN is not propagated reliably: the
// LBVH checks its leaf boxes for NaN and Inf itself.
TRYON_INLINE Vec3 min3(Vec3 a, Vec3 b) { return {min_f(a.x, b.x), min_f(a.y, b.y), min_f(a.z, b.z)}; }
TRYON_INLINE Vec3 max3(Vec3 a, Vec3 b) { return {max_f(a.x, b.x), max_f(a.y, b.y), max_f(a.z, b.z)}; }
TRYON_INLINE bool is_finite(float v) { return v - v == 0.f; }
TRYON_INLINE bool is_finite(Vec3 a) { return is_finite(a.x) && is_finite(a.y) && is_finite(a.z); }

struct Tri {
  int a, b, c;
};

}  // namespace tryon
