// Garments generated around a body: a skirt, a tube of `rings` x `segments`
// vertices about the vertical (y) axis, fitted to the body's pose.
//
// The procedure, per ring at height y and per segment at angle phi:
//  1. The axis is the mean (x, z) of the body vertices between `bottom` and
//     `top` whose distance from the first guess (the plain mean) is below
//     `max_radius` (arms and hands are left out that way).
//  2. The ring's radius at phi is the largest radial distance of those body
//     vertices within a band of two ring spacings around y and two segment
//     widths around phi, plus `clearance`.
//  3. Going down, radii never shrink (a skirt hangs; it does not wrap under
//     the hips), and each ring widens by `flare` times its depth below `top`.
//  4. Angles with no body vertex take the ring's largest radius.
// The top ring is row 0 (vertices 0 .. segments-1), ordered by angle.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/procedural.hpp"

namespace tryon {

struct SkirtSpec {
  float top = 0.95f, bottom = 0.6f;  // heights (y, m) of the first and last ring
  int rings = 30, segments = 96;
  float clearance = 0.01f;   // gap to the body (m)
  float flare = 0.3f;        // extra radius per metre below the top
  float max_radius = 0.3f;   // body vertices farther from the axis are ignored (m)
  void validate() const {
    auto fail = [](const std::string& w) { throw InputError("tryon::SkirtSpec: " + w); };
    if (!(top > bottom) || !std::isfinite(top) || !std::isfinite(bottom)) fail("top must be above bottom");
    if (rings < 2 || segments < 3 || rings > 4096 || segments > 4096) fail("rings in [2, 4096], segments in [3, 4096]");
    if (!(clearance > 0.f) || !(flare >= 0.f) || !(max_radius > 0.f)) fail("clearance and max_radius must be positive, flare non-negative");
  }
};

// Step 1: the skirt's axis (x, z) around the body vertices between the heights.
inline std::pair<float, float> skirt_axis(const std::vector<Vec3>& body, const SkirtSpec& spec) {
  spec.validate();
  const float ring_step = (spec.top - spec.bottom) / static_cast<float>(spec.rings - 1);
  auto mean_xz = [&](float cx, float cz, float limit) {
    double sx = 0, sz = 0;
    int n = 0;
    for (const Vec3& p : body)
      if (p.y >= spec.bottom - ring_step && p.y <= spec.top + ring_step &&
          std::hypot(p.x - cx, p.z - cz) < limit) {
        sx += p.x;
        sz += p.z;
        ++n;
      }
    if (n == 0) throw InputError("fit_skirt: no body vertex between the heights " + std::to_string(spec.bottom) +
                                 " and " + std::to_string(spec.top));
    return std::pair<float, float>{static_cast<float>(sx / n), static_cast<float>(sz / n)};
  };
  const auto guess = mean_xz(0.f, 0.f, 1e30f);
  return mean_xz(guess.first, guess.second, spec.max_radius);
}

// The body triangles the skirt is fitted to: all three corners within
// max_radius of the axis. Binding the waistband to these alone keeps it off
// an arm that hangs beside the hips.
inline std::vector<char> skirt_body_triangles(const std::vector<Vec3>& body, const std::vector<Tri>& triangles,
                                              const SkirtSpec& spec) {
  const std::pair<float, float> axis = skirt_axis(body, spec);  // not a structured binding:
  const float cx = axis.first, cz = axis.second;  // clang 14 cannot capture one in a lambda
  std::vector<char> mask(triangles.size(), 0);
  auto near_axis = [&](int v) { return std::hypot(body[v].x - cx, body[v].z - cz) < spec.max_radius; };
  for (std::size_t t = 0; t < triangles.size(); ++t)
    mask[t] = near_axis(triangles[t].a) && near_axis(triangles[t].b) && near_axis(triangles[t].c);
  return mask;
}

inline TriMesh fit_skirt(const std::vector<Vec3>& body, const SkirtSpec& spec) {
  spec.validate();
  const float pi = 3.14159265358979f;
  const float ring_step = (spec.top - spec.bottom) / static_cast<float>(spec.rings - 1);
  const float seg_step = 2.f * pi / static_cast<float>(spec.segments);
  // 1. The axis.
  const std::pair<float, float> axis = skirt_axis(body, spec);
  const float cx = axis.first, cz = axis.second;
  // 2. Radii from the body.
  std::vector<float> radius(static_cast<std::size_t>(spec.rings) * spec.segments, -1.f);
  for (const Vec3& p : body) {
    const float dx = p.x - cx, dz = p.z - cz, r = std::hypot(dx, dz);
    if (r >= spec.max_radius) continue;
    const float phi = std::atan2(dz, dx);
    for (int i = 0; i < spec.rings; ++i) {
      const float y = spec.top - i * ring_step;
      if (std::fabs(p.y - y) > 2.f * ring_step) continue;
      for (int j = 0; j < spec.segments; ++j) {
        float d = std::fabs(phi - (j * seg_step - pi));
        d = std::min(d, 2.f * pi - d);
        if (d <= 2.f * seg_step) {
          float& slot = radius[static_cast<std::size_t>(i) * spec.segments + j];
          slot = std::max(slot, r + spec.clearance);
        }
      }
    }
  }
  TriMesh m;
  std::vector<float> above(spec.segments, 0.f);
  for (int i = 0; i < spec.rings; ++i) {
    float* ring = &radius[static_cast<std::size_t>(i) * spec.segments];
    const float widest = *std::max_element(ring, ring + spec.segments);
    for (int j = 0; j < spec.segments; ++j) {
      float r = ring[j] > 0.f ? ring[j] : std::max(widest, spec.clearance);  // 4.
      r = std::max(r, above[j]);                                            // 3.
      above[j] = r;
      const float depth = i * ring_step, phi = j * seg_step - pi;
      const float rr = r + spec.flare * depth;
      m.vertices.push_back({cx + rr * std::cos(phi), spec.top - depth, cz + rr * std::sin(phi)});
    }
  }
  // Quads split along alternating diagonals; triangles face outward.
  for (int i = 0; i + 1 < spec.rings; ++i)
    for (int j = 0; j < spec.segments; ++j) {
      const int a = i * spec.segments + j, b = i * spec.segments + (j + 1) % spec.segments;
      const int c = a + spec.segments, d = b + spec.segments;
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({b, d, c});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      }
    }
  return m;
}

}  // namespace tryon
