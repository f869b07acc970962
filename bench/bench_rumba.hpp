// The shipped bodies with garments, for the benchmarks. The mannequin (the Rumba dance: 12,811 vertices, 25,472 triangles)
// wearing the shipped dress, or a skirt generated around it (fit_skirt, its
// top ring bound to the waist) of a chosen size. The scene data is unpacked
// into the build folder (TRYON_BENCH_DATA).
#pragma once

#include <string>
#include <vector>

#include "tryon/io/scene_setup.hpp"

#ifndef TRYON_BENCH_DATA
#define TRYON_BENCH_DATA "data"
#endif
#ifndef TRYON_BENCH_SCENES
#define TRYON_BENCH_SCENES "examples/scenes"
#endif

namespace bench {
using namespace tryon;

struct RumbaCase {
  Garment garment;
  Body body;
  SimParams params;
  std::vector<MatrixX3f> poses;  // the body's first `frames` poses, then back (a loop without a jump)
  std::vector<std::vector<JointTransform>> joints;  // skinned bodies: the same frames as joint transforms
};

inline RumbaCase rumba_case(const io::Scene& scene, int frames) {
  const io::BodyFrames body(scene, 0);
  const std::vector<Vec3> pose0 = body.vertices(0);
  RumbaCase c;
  c.garment = io::build_cloth(scene, pose0, body.triangles()).garment;
  c.body = Body{to_matrix(pose0), to_matrix(body.triangles()), {}};
  if (body.skinned()) c.body.skin = body.gltf()->skin;
  c.params = io::sim_params(scene, body.fps());
  const int n = std::min(frames, body.count());
  for (int k = 0; k < n; ++k) {
    c.poses.push_back(to_matrix(body.vertices(k)));
    if (body.skinned()) c.joints.push_back(body.joints(k));
  }
  for (int k = n - 2; k > 0; --k) {
    c.poses.push_back(c.poses[static_cast<std::size_t>(k)]);
    if (body.skinned()) c.joints.push_back(c.joints[static_cast<std::size_t>(k)]);
  }
  return c;
}

// The shipped dress (15,656 vertices, 851 stitches), as tryon-drape runs it.
inline RumbaCase rumba_dress(int frames) {
  return rumba_case(io::load_scene(std::string(TRYON_BENCH_SCENES) + "/rumba_dress.json", TRYON_BENCH_DATA), frames);
}

// A skirt of rings x segments vertices from the waist (1.0 m) to below the
// hips (0.6 m).
inline RumbaCase rumba_skirt(int rings, int segments, int frames) {
  io::Scene scene = io::load_scene(std::string(TRYON_BENCH_SCENES) + "/rumba_dress.json", TRYON_BENCH_DATA);
  io::GarmentSource skirt;
  skirt.skirt = true;
  skirt.skirt_spec.top = 1.0f;
  skirt.skirt_spec.bottom = 0.6f;
  skirt.skirt_spec.rings = rings;
  skirt.skirt_spec.segments = segments;
  skirt.skirt_spec.clearance = 0.015f;
  skirt.skirt_spec.flare = 0.2f;
  skirt.skirt_spec.max_radius = 0.2f;
  skirt.attach_top_ring = true;
  scene.garments = {skirt};
  scene.resolve_initial = true;
  return rumba_case(scene, frames);
}

// CesiumMan's skinned walk (glTF) with its generated skirt at rings x
// segments vertices (the shipped scene has 30 x 96).
inline RumbaCase cesium_skirt(int rings, int segments, int frames) {
  io::Scene scene = io::load_scene(std::string(TRYON_BENCH_SCENES) + "/cesiumman_skirt.json", TRYON_BENCH_DATA);
  scene.garments.at(0).skirt_spec.rings = rings;
  scene.garments.at(0).skirt_spec.segments = segments;
  return rumba_case(scene, frames);
}

}  // namespace bench
