// Helpers that bind garment vertices to the body (waistbands, shoulder straps).
#pragma once

#include <cfloat>
#include <vector>

#include "tryon/backends/cpu.hpp"
#include "tryon/simulator.hpp"

namespace tryon {

// The body at its rest pose with a CPU LBVH, for nearest-triangle questions.
class RestBody {
 public:
  explicit RestBody(const Body& body) : verts_(to_vec3(body.rest_vertices)), tris_(to_tris(body.triangles)) {
    validate_mesh(verts_, tris_, "body");
    boxes_.resize(tris_.size());
    for (std::size_t t = 0; t < tris_.size(); ++t)
      boxes_[t] = triangle_aabb(verts_[tris_[t].a], verts_[tris_[t].b], verts_[tris_[t].c]);
    tree_.build(boxes_.data(), static_cast<int>(boxes_.size()));
  }
  // The nearest triangle to p closer than sqrt(max_distance2), or prim -1;
  // with `allowed`, only among the triangles it marks.
  Nearest nearest(Vec3 p, float max_distance2, const std::vector<char>* allowed = nullptr) const {
    return query_nearest(tree_.view(), p, max_distance2, [&](int t) {
      if (allowed && !(*allowed)[t]) return INFINITY;  // beyond any radius, FLT_MAX included
      return length_squared(p - closest_point_on_triangle(p, verts_[tris_[t].a], verts_[tris_[t].b],
                                                          verts_[tris_[t].c]).point);
    });
  }
  const std::vector<Vec3>& vertices() const { return verts_; }
  const std::vector<Tri>& triangles() const { return tris_; }

 private:
  std::vector<Vec3> verts_;
  std::vector<Tri> tris_;
  std::vector<Aabb> boxes_;
  CpuBackend backend_;
  Lbvh<CpuBackend> tree_{backend_};
};

// The garment vertices closer than `distance` to the body at its rest pose,
// whose height (y) is at least `min_y`.
inline std::vector<int> vertices_near_body(const MatrixX3f& garment, const Body& body, float distance,
                                           float min_y = -FLT_MAX) {
  const RestBody rest(body);
  const std::vector<Vec3> gv = to_vec3(garment);
  std::vector<int> out;
  for (std::size_t i = 0; i < gv.size(); ++i)
    if (gv[i].y >= min_y && rest.nearest(gv[i], distance * distance).prim >= 0) out.push_back(static_cast<int>(i));
  return out;
}

// Binds each listed garment vertex to its nearest body triangle at the rest
// pose: the barycentric weights of its projection on the triangle's plane and
// its height above it, so that the binding reproduces the vertex exactly at
// the rest pose and carries it along at every other pose.
// `allowed` (one flag a body triangle) restricts the triangles bound to.
inline std::vector<Attachment> bind_to_body(const MatrixX3f& garment, const std::vector<int>& vertices,
                                            const Body& body, const std::vector<char>* allowed = nullptr) {
  const RestBody rest(body);
  if (allowed && allowed->size() != rest.triangles().size())
    throw InputError("bind_to_body: the triangle mask has " + std::to_string(allowed->size()) + " flags for " +
                     std::to_string(rest.triangles().size()) + " triangles");
  const std::vector<Vec3>& bv = rest.vertices();
  const std::vector<Vec3> gv = to_vec3(garment);
  std::vector<Attachment> out;
  for (int v : vertices) {
    if (v < 0 || v >= static_cast<int>(gv.size()))
      throw InputError("bind_to_body: garment vertex " + std::to_string(v) + " out of range");
    const Vec3 p = gv[v];
    const Nearest hit = rest.nearest(p, FLT_MAX, allowed);
    if (hit.prim < 0) throw InputError("bind_to_body: no allowed body triangle for vertex " + std::to_string(v));
    const Tri f = rest.triangles()[hit.prim];
    float a, b, c;
    if (!project_barycentric(p, bv[f.a], bv[f.b], bv[f.c], a, b, c))
      throw InputError("bind_to_body: vertex " + std::to_string(v) + " is nearest to a degenerate body triangle");
    const float offset = dot(p - bv[f.a], triangle_normal(bv[f.a], bv[f.b], bv[f.c]));
    out.push_back({v, hit.prim, a, b, c, offset});
  }
  return out;
}

}  // namespace tryon
