// glTF 2.0 output of an animation (through tinygltf): each mesh is its first
// frame plus one morph target per later frame, and one animation steps the
// morph weights frame by frame, so Blender, three.js or any glTF viewer
// plays it.
#pragma once

#include <tiny_gltf.h>

#include <algorithm>
#include <cfloat>
#include <cstring>
#include <string>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/procedural.hpp"

namespace tryon::io {

struct AnimatedMesh {
  std::string name;
  std::vector<Tri> triangles;
  std::vector<std::vector<Vec3>> frames;  // same vertex count in each
};

namespace gltf_detail {
// Appends bytes to the single buffer and returns a view on them.
inline int add_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}
inline int add_vec3_accessor(tinygltf::Model& m, const std::vector<Vec3>& v) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, v.data(), v.size() * sizeof(Vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = v.size();
  Vec3 lo{FLT_MAX, FLT_MAX, FLT_MAX}, hi{-FLT_MAX, -FLT_MAX, -FLT_MAX};
  for (const Vec3& p : v) {
    lo = min3(lo, p);
    hi = max3(hi, p);
  }
  a.minValues = {lo.x, lo.y, lo.z};  // required for POSITION, in targets too
  a.maxValues = {hi.x, hi.y, hi.z};
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}
inline int add_float_accessor(tinygltf::Model& m, const std::vector<float>& v, bool bounds) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, v.data(), v.size() * sizeof(float), 0);
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = v.size();
  if (bounds) {
    a.minValues = {*std::min_element(v.begin(), v.end())};
    a.maxValues = {*std::max_element(v.begin(), v.end())};
  }
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}
}  // namespace gltf_detail

// Writes a binary glTF (.glb) of the meshes, `fps` frames a second.
inline void write_gltf_animation(const std::string& path, const std::vector<AnimatedMesh>& meshes, float fps) {
  using namespace gltf_detail;
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "tryon";
  m.buffers.resize(1);
  tinygltf::Animation anim;
  anim.name = "drape";
  tinygltf::Scene scene;
  for (const AnimatedMesh& am : meshes) {
    if (am.frames.empty()) throw Error(path + ": mesh '" + am.name + "' has no frames");
    const std::vector<Vec3>& base = am.frames[0];
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = add_vec3_accessor(m, base);
    std::vector<unsigned> index;
    for (const Tri& t : am.triangles) index.insert(index.end(), {unsigned(t.a), unsigned(t.b), unsigned(t.c)});
    tinygltf::Accessor ia;
    ia.bufferView = add_view(m, index.data(), index.size() * sizeof(unsigned), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    ia.type = TINYGLTF_TYPE_SCALAR;
    ia.count = index.size();
    m.accessors.push_back(ia);
    prim.indices = static_cast<int>(m.accessors.size()) - 1;
    const std::size_t targets = am.frames.size() - 1;
    for (std::size_t k = 1; k < am.frames.size(); ++k) {
      if (am.frames[k].size() != base.size())
        throw Error(path + ": frame " + std::to_string(k) + " of '" + am.name + "' has another vertex count");
      std::vector<Vec3> delta(base.size());
      for (std::size_t i = 0; i < base.size(); ++i) delta[i] = am.frames[k][i] - base[i];
      prim.targets.push_back({{"POSITION", add_vec3_accessor(m, delta)}});
    }
    tinygltf::Mesh mesh;
    mesh.name = am.name;
    mesh.primitives.push_back(prim);
    mesh.weights.assign(targets, 0.0);
    m.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = am.name;
    node.mesh = static_cast<int>(m.meshes.size()) - 1;
    m.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
    if (targets == 0) continue;
    // Frame k shows target k alone (frame 0: none), held until the next frame.
    std::vector<float> times(am.frames.size()), weights(am.frames.size() * targets, 0.f);
    for (std::size_t k = 0; k < am.frames.size(); ++k) {
      times[k] = static_cast<float>(k) / fps;
      if (k > 0) weights[k * targets + (k - 1)] = 1.f;
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = add_float_accessor(m, times, true);
    sampler.output = add_float_accessor(m, weights, false);
    sampler.interpolation = "STEP";
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(anim.samplers.size()) - 1;
    channel.target_node = scene.nodes.back();
    channel.target_path = "weights";
    anim.channels.push_back(channel);
  }
  if (!anim.channels.empty()) m.animations.push_back(anim);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, path, true, true, false, true)) throw Error(path + ": cannot write the glTF file");
}

}  // namespace tryon::io
