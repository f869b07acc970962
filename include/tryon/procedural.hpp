// Procedural meshes for tests, benchmarks and examples: a cloth grid, and
// closed bodies (sphere, box, capsule) with outward-facing triangles.
#pragma once

#include <cmath>
#include <vector>

#include "tryon/math.hpp"

namespace tryon {

struct TriMesh {
  std::vector<Vec3> vertices;
  std::vector<Tri> triangles;
};

// A (nx+1) x (nz+1) vertex grid in the y = height plane, centred on the origin,
// `size` wide in x and z. Vertex (i, j) is index j*(nx+1) + i.
inline TriMesh make_grid(int nx, int nz, float size_x, float size_z, float height) {
  TriMesh m;
  for (int j = 0; j <= nz; ++j)
    for (int i = 0; i <= nx; ++i)
      m.vertices.push_back({size_x * (static_cast<float>(i) / nx - 0.5f), height,
                            size_z * (static_cast<float>(j) / nz - 0.5f)});
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      // Alternate the diagonal so the grid has no preferred shear direction.
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({a, c, b});
        m.triangles.push_back({b, c, d});
      } else {
        m.triangles.push_back({a, c, d});
        m.triangles.push_back({a, d, b});
      }
    }
  return m;
}

// A UV sphere; the triangles face outward.
inline TriMesh make_sphere(Vec3 centre, float radius, int slices, int stacks) {
  TriMesh m;
  const float pi = 3.14159265358979f;
  m.vertices.push_back(centre + Vec3{0.f, radius, 0.f});
  for (int s = 1; s < stacks; ++s) {
    const float phi = pi * s / stacks;
    for (int k = 0; k < slices; ++k) {
      const float th = 2.f * pi * k / slices;
      m.vertices.push_back(centre + Vec3{radius * sinf(phi) * cosf(th), radius * cosf(phi), radius * sinf(phi) * sinf(th)});
    }
  }
  m.vertices.push_back(centre + Vec3{0.f, -radius, 0.f});
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int s, int k) { return 1 + (s - 1) * slices + (k % slices); };
  for (int k = 0; k < slices; ++k) m.triangles.push_back({0, ring(1, k + 1), ring(1, k)});
  for (int s = 1; s < stacks - 1; ++s)
    for (int k = 0; k < slices; ++k) {
      m.triangles.push_back({ring(s, k), ring(s, k + 1), ring(s + 1, k)});
      m.triangles.push_back({ring(s, k + 1), ring(s + 1, k + 1), ring(s + 1, k)});
    }
  for (int k = 0; k < slices; ++k) m.triangles.push_back({south, ring(stacks - 1, k), ring(stacks - 1, k + 1)});
  return m;
}

// An axis-aligned box from lo to hi, each face split into n x n quads.
inline TriMesh make_box(Vec3 lo, Vec3 hi, int n) {
  TriMesh m;
  // Each face: origin, two edge vectors whose cross product points outward.
  const Vec3 e = hi - lo;
  const Vec3 faces[6][3] = {
      {{lo.x, lo.y, lo.z}, {0, e.y, 0}, {e.x, 0, 0}},     // z = lo
      {{lo.x, lo.y, hi.z}, {e.x, 0, 0}, {0, e.y, 0}},     // z = hi
      {{lo.x, lo.y, lo.z}, {0, 0, e.z}, {0, e.y, 0}},     // x = lo
      {{hi.x, lo.y, lo.z}, {0, e.y, 0}, {0, 0, e.z}},     // x = hi
      {{lo.x, lo.y, lo.z}, {e.x, 0, 0}, {0, 0, e.z}},     // y = lo
      {{lo.x, hi.y, lo.z}, {0, 0, e.z}, {e.x, 0, 0}},     // y = hi
  };
  // Shared corner and edge vertices are welded by position through an index map.
  auto key = [&](Vec3 p) {
    auto q = [](float v, float l, float s) { return static_cast<long>(std::lround((v - l) / (s > 0 ? s : 1) * 4 * 1024)); };
    return (q(p.x, lo.x, e.x) * 8193 + q(p.y, lo.y, e.y)) * 8193 + q(p.z, lo.z, e.z);
  };
  std::vector<std::pair<long, int>> seen;
  auto vertex = [&](Vec3 p) {
    const long k = key(p);
    for (const auto& s : seen)
      if (s.first == k) return s.second;
    m.vertices.push_back(p);
    seen.push_back({k, static_cast<int>(m.vertices.size()) - 1});
    return static_cast<int>(m.vertices.size()) - 1;
  };
  for (const auto& f : faces) {
    std::vector<int> id((n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) id[j * (n + 1) + i] = vertex(f[0] + f[1] * (float(i) / n) + f[2] * (float(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = id[j * (n + 1) + i], b = id[j * (n + 1) + i + 1], c = id[(j + 1) * (n + 1) + i],
                  d = id[(j + 1) * (n + 1) + i + 1];
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      }
  }
  return m;
}

// A capsule along the x axis from x0 to x1 (hemispherical caps), outward faces.
inline TriMesh make_capsule(float x0, float x1, float radius, Vec3 centre, int slices, int rings) {
  TriMesh m = make_sphere(Vec3{0.f, 0.f, 0.f}, radius, slices, 2 * rings);
  // Rotate the sphere's y axis onto x and stretch the halves apart.
  for (Vec3& v : m.vertices) {
    const Vec3 r{v.y, -v.x, v.z};
    const float shift = r.x >= 0.f ? x1 : x0;
    v = centre + Vec3{r.x + shift, r.y, r.z};
  }
  return m;
}

inline void translate(TriMesh& m, Vec3 d) {
  for (Vec3& v : m.vertices) v += d;
}

}  // namespace tryon
