// Helpers that bind garment vertices to the body (waistbands, shoulder straps).
#pragma once

#include <cfloat>
#include <vector>

#include "tryon/backends/cpu.hpp"
#include "tryon/simulator.hpp"

namespace tryon {

// The garment vertices closer than `distance` to the body at its rest pose,
// whose height (y) is at least `min_y`.
inline std::vector<int> vertices_near_body(const MatrixX3f& garment, const Body& body, float distance,
                                           float min_y = -FLT_MAX) {
  const std::vector<Vec3> bv = to_vec3(body.rest_vertices), gv = to_vec3(garment);
  const std::vector<Tri> bt = to_tris(body.triangles);
  validate_mesh(bv, bt, "body");
  std::vector<Aabb> boxes(bt.size());
  for (std::size_t t = 0; t < bt.size(); ++t) boxes[t] = triangle_aabb(bv[bt[t].a], bv[bt[t].b], bv[bt[t].c]);
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  std::vector<int> out;
  for (std::size_t i = 0; i < gv.size(); ++i) {
    if (gv[i].y < min_y) continue;
    const Nearest hit = query_nearest(tree.view(), gv[i], distance * distance, [&](int t) {
      return length_squared(gv[i] - closest_point_on_triangle(gv[i], bv[bt[t].a], bv[bt[t].b], bv[bt[t].c]).point);
    });
    if (hit.prim >= 0) out.push_back(static_cast<int>(i));
  }
  return out;
}

// Binds each listed garment vertex to its nearest body triangle at the rest
// pose: the barycentric weights of its projection on the triangle's plane and
// its height above it, so that the binding reproduces the vertex exactly at
// the rest pose and carries it along at every other pose.
inline std::vector<Attachment> bind_to_body(const MatrixX3f& garment, const std::vector<int>& vertices,
                                            const Body& body) {
  const std::vector<Vec3> bv = to_vec3(body.rest_vertices), gv = to_vec3(garment);
  const std::vector<Tri> bt = to_tris(body.triangles);
  validate_mesh(bv, bt, "body");
  std::vector<Aabb> boxes(bt.size());
  for (std::size_t t = 0; t < bt.size(); ++t) boxes[t] = triangle_aabb(bv[bt[t].a], bv[bt[t].b], bv[bt[t].c]);
  CpuBackend be;
  Lbvh<CpuBackend> tree(be);
  tree.build(boxes.data(), static_cast<int>(boxes.size()));
  std::vector<Attachment> out;
  for (int v : vertices) {
    if (v < 0 || v >= static_cast<int>(gv.size()))
      throw InputError("bind_to_body: garment vertex " + std::to_string(v) + " out of range");
    const Vec3 p = gv[v];
    const Nearest hit = query_nearest(tree.view(), p, FLT_MAX, [&](int t) {
      return length_squared(p - closest_point_on_triangle(p, bv[bt[t].a], bv[bt[t].b], bv[bt[t].c]).point);
    });
    const Tri f = bt[hit.prim];
    float a, b, c;
    if (!project_barycentric(p, bv[f.a], bv[f.b], bv[f.c], a, b, c))
      throw InputError("bind_to_body: vertex " + std::to_string(v) + " is nearest to a degenerate body triangle");
    const float offset = dot(p - bv[f.a], triangle_normal(bv[f.a], bv[f.b], bv[f.c]));
    out.push_back({v, hit.prim, a, b, c, offset});
  }
  return out;
}

}  // namespace tryon
