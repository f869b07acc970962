// A scene file made ready to simulate: the body frame by frame (a mesh
// sequence or a skinned glTF) and the garments joined into one cloth on the
// body's first pose, with stitches, rest shapes and attachments. Used by
// tryon-drape and the benchmarks.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tryon/attach.hpp"
#include "tryon/fit.hpp"
#include "tryon/io/gltf.hpp"
#include "tryon/io/mesh.hpp"
#include "tryon/io/scene.hpp"
#include "tryon/simulator.hpp"

namespace tryon {
namespace io {

// The body, frame by frame: a mesh sequence or a skinned glTF.
class BodyFrames {
 public:
  BodyFrames(const io::Scene& s, int loop) : transform_(s.body_transform) {
    if (!s.body_gltf.empty()) {
      gltf_ = std::make_unique<io::GltfBody>(io::GltfBody::read(s.body_gltf, s.body_transform));
      triangles_ = gltf_->triangles;
      fps_ = s.fps > 0.f ? s.fps : static_cast<float>(gltf_->frame_rate);
      if (!(fps_ > 0.f)) throw InputError(s.body_gltf + ": the animation has one keyframe; give body.fps");
      if (std::fabs(fps_ - std::round(fps_)) < 0.01f) fps_ = std::round(fps_);  // keyframe times are rounded
      available_ = static_cast<int>(std::floor(gltf_->duration * fps_ + 1e-3)) + 1;
    } else {
      files_ = io::sequence_files(s.body_sequence);
      first_mesh_ = io::read_mesh(files_[0]);
      triangles_ = first_mesh_.triangles;
      fps_ = s.fps > 0.f ? s.fps : 25.f;
      available_ = static_cast<int>(files_.size());
    }
    first_ = s.first_frame;
    if (first_ >= available_)
      throw InputError(s.path + ": frames.first is " + std::to_string(first_) + " but the body has " +
                       std::to_string(available_) + " frames");
    count_ = available_ - first_;
    if (s.frame_count > count_ && loop <= 0)  // never cut a run short without saying so
      throw InputError(s.path + ": " + std::to_string(s.frame_count) + " frames asked for, but the body has " +
                       std::to_string(count_) + " from frame " + std::to_string(first_) +
                       " (a loop runs longer: tryon-drape --loop)");
    if (s.frame_count > 0) count_ = s.frame_count;
    if (loop > 0) count_ = loop;  // looped: the sequence back and forth, the glTF cycle over and over
    if (count_ < 2) throw InputError(s.path + ": need at least two body frames");
    if (loop > 0 && !gltf_)  // read every frame now, so that memory stays flat during the run
      for (int k = 0; k < std::min(count_, 2 * available_); ++k) vertices(k);
  }

  int count() const { return count_; }
  float fps() const { return fps_; }
  bool skinned() const { return gltf_ != nullptr; }
  const std::vector<Tri>& triangles() const { return triangles_; }
  const io::GltfBody* gltf() const { return gltf_.get(); }

  double time(int k) const {  // glTF: seconds into the animation
    const double t = (first_ + k) / static_cast<double>(fps_);
    return gltf_->duration > 0 ? std::fmod(t, gltf_->duration) : 0.0;
  }
  std::vector<JointTransform> joints(int k) const { return gltf_->joint_transforms(time(k)); }
  std::vector<Vec3> vertices(int k) const {
    if (gltf_) return gltf_->vertices_at(time(k));
    const int n = available_ - first_, period = 2 * (n - 1);
    int i = k;
    if (i >= n && period > 0) {  // ping-pong, so that a loop has no jump
      i %= period;
      if (i >= n) i = period - i;
    }
    std::vector<Vec3>& cached = cache_[i];
    if (cached.empty()) {  // read once: a looped run visits each frame many times
      TriMesh m = i == 0 && first_ == 0 ? first_mesh_ : io::read_sequence_frame(files_[first_ + i], first_mesh_);
      for (Vec3& p : m.vertices) p = transform_.apply(p);
      cached = std::move(m.vertices);
    }
    return cached;
  }

 private:
  io::BodyTransform transform_;
  std::unique_ptr<io::GltfBody> gltf_;
  std::vector<std::string> files_;
  TriMesh first_mesh_;
  std::vector<Tri> triangles_;
  mutable std::map<int, std::vector<Vec3>> cache_;
  float fps_ = 25.f;
  int first_ = 0, count_ = 0, available_ = 0;
};

// The garments of the scene, joined into one cloth on the body's first pose.
struct ClothSetup {
  TriMesh start;
  std::vector<Vec3> rest;  // empty: the start shape
  Garment garment;
  int welded = 0, triangulated = 0;
};

inline ClothSetup build_cloth(const io::Scene& s, const std::vector<Vec3>& pose0, const std::vector<Tri>& body_tris) {
  ClothSetup c;
  const Body body{to_matrix(pose0), to_matrix(body_tris), {}};
  std::vector<Stitch> stitches;
  std::vector<int> attach, waistband;  // waistbands bind to the body triangles their skirt was fitted to
  std::vector<char> waistband_triangles;
  bool any_rest = false;
  for (const io::GarmentSource& g : s.garments) {
    TriMesh m;
    int split = 0;
    if (g.skirt) {
      m = fit_skirt(pose0, g.skirt_spec);
    } else {
      m = io::read_mesh(g.mesh, &split);
      c.triangulated += split;
    }
    if (g.vertices > 0) {
      if (g.vertices > static_cast<int>(m.vertices.size()))
        throw InputError(g.mesh + ": 'vertices' is " + std::to_string(g.vertices) + " but the mesh has " +
                         std::to_string(m.vertices.size()));
      m = io::take_vertices(m, g.vertices);
    }
    std::vector<Vec3> rest;
    if (!g.rest_shape.empty()) {
      TriMesh r = io::read_mesh(g.rest_shape);
      if (g.vertices > 0) r = io::take_vertices(r, g.vertices);
      if (r.vertices.size() != m.vertices.size() || r.triangles.size() != m.triangles.size())
        throw InputError(g.rest_shape + ": the rest shape has " + std::to_string(r.vertices.size()) + " vertices and " +
                         std::to_string(r.triangles.size()) + " triangles, the garment " +
                         std::to_string(m.vertices.size()) + " and " + std::to_string(m.triangles.size()));
      rest = r.vertices;
      any_rest = true;
    }
    std::vector<Stitch> own;
    if (!g.stitches.empty()) {
      if (g.weld > 0.f) throw InputError(s.path + ": 'stitches' and 'weld' renumber differently: use one of them");
      own = io::read_stitches(g.stitches, static_cast<int>(m.vertices.size()));
    }
    if (g.weld > 0.f) {
      if (!rest.empty()) throw InputError(s.path + ": 'rest_shape' and 'weld' renumber differently: use one of them");
      c.welded += io::weld(m, g.weld);
    }
    translate(m, g.offset);
    const int base = static_cast<int>(c.start.vertices.size());
    if (g.attach_within > 0.f) {
      const MatrixX3f x = to_matrix(m.vertices);
      for (int v : vertices_near_body(x, body, g.attach_within, g.attach_above)) attach.push_back(base + v);
    }
    if (g.attach_top_ring) {
      const std::vector<char> mask = skirt_body_triangles(pose0, body_tris, g.skirt_spec);
      if (waistband_triangles.empty()) waistband_triangles.assign(mask.size(), 0);
      for (std::size_t t = 0; t < mask.size(); ++t) waistband_triangles[t] |= mask[t];
      for (int v = 0; v < g.skirt_spec.segments; ++v) waistband.push_back(base + v);
    }
    for (Stitch st : own) {
      st.a += base;
      st.b += base;
      st.c += base;
      stitches.push_back(st);
    }
    if (rest.empty()) rest = m.vertices;
    c.rest.insert(c.rest.end(), rest.begin(), rest.end());
    for (const Tri& t : m.triangles) c.start.triangles.push_back({t.a + base, t.b + base, t.c + base});
    c.start.vertices.insert(c.start.vertices.end(), m.vertices.begin(), m.vertices.end());
  }
  if (!any_rest) c.rest.clear();
  c.garment = Garment{to_matrix(c.start.vertices), to_matrix(c.start.triangles),
                      c.rest.empty() ? MatrixX3f() : to_matrix(c.rest), stitches, {}, {}};
  std::sort(attach.begin(), attach.end());
  attach.erase(std::unique(attach.begin(), attach.end()), attach.end());
  if (!attach.empty()) c.garment.attachments = bind_to_body(c.garment.positions, attach, body);
  waistband.erase(std::remove_if(waistband.begin(), waistband.end(),
                                 [&](int v) { return std::binary_search(attach.begin(), attach.end(), v); }),
                  waistband.end());
  if (!waistband.empty()) {
    const std::vector<Attachment> w = bind_to_body(c.garment.positions, waistband, body, &waistband_triangles);
    c.garment.attachments.insert(c.garment.attachments.end(), w.begin(), w.end());
  }
  return c;
}

// The simulation parameters a scene asks for, at the body's frame rate.
inline SimParams sim_params(const Scene& scene, float fps) {
  SimParams p;
  p.frame_dt = 1.f / fps;
  p.iterations = scene.iterations;
  p.thickness = scene.thickness;
  p.relaxation = scene.relaxation;
  p.contact_refreshes = scene.contact_refreshes;
  p.refresh_lead = scene.refresh_lead;
  p.first_query_lag = scene.first_query_lag;
  p.collision_radius = std::max(p.collision_radius, scene.thickness);
  p.material = Material::by_name(scene.material);
  p.resolve_initial_penetration = scene.resolve_initial;
  p.feature_points = scene.feature_points;
  p.face_collisions = scene.face_collisions;
  p.frame_path = frame_path_by_name(scene.frame_path);
  p.solver = solver_by_name(scene.solver);
  return p;
}

}  // namespace io
}  // namespace tryon
