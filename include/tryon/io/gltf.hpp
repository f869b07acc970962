// glTF 2.0 through tinygltf.
//  - Input: a skinned, animated body (read_gltf_body): its bind mesh, skin
//    and joint animation, evaluated at any time t into one transform a joint
//    for Simulator::step_skinned.
//  - Output: an animation (write_gltf_animation): each mesh is its first
//    frame plus one morph target per later frame, and one animation steps the
//    morph weights frame by frame, so Blender, three.js or any glTF viewer
//    plays it.
#pragma once

#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <cfloat>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/procedural.hpp"
#include "tryon/skinning.hpp"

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

// The explicit transform from the file's world space to the simulation's:
// p' = scale * R p + offset, where R is applied first as a turn about x. The
// glTF convention is Y-up in metres; `z_up_to_y_up` (R = -90 degrees about x)
// is for files that are Z-up without a root node that turns them.
struct BodyTransform {
  float scale = 1.f;
  bool z_up_to_y_up = false;
  Vec3 offset{0.f, 0.f, 0.f};
  Vec3 apply(Vec3 p) const {
    if (z_up_to_y_up) p = {p.x, p.z, -p.y};
    return scale * p + offset;
  }
  bool is_identity() const { return scale == 1.f && !z_up_to_y_up && offset == Vec3{0.f, 0.f, 0.f}; }
};

namespace gltf_detail {
using Mat4 = std::array<double, 16>;  // column-major, as glTF stores matrices

inline Mat4 mat_identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }
inline Mat4 mat_mul(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      double v = 0;
      for (int k = 0; k < 4; ++k) v += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = v;
    }
  return c;
}
// T * R * S from a translation, a unit quaternion (x, y, z, w) and a scale.
inline Mat4 mat_trs(const std::array<double, 3>& t, std::array<double, 4> q, const std::array<double, 3>& s) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0) for (double& c : q) c /= n;
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
                       2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)};  // column-major
  Mat4 m{};
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m[col * 4 + row] = r[col * 3 + row] * s[col];
  m[12] = t[0];
  m[13] = t[1];
  m[14] = t[2];
  m[15] = 1;
  return m;
}

// Reads `components` numbers an element of an accessor as floats (integer
// types normalized when the accessor says so), with every offset checked
// against its buffer.
inline std::vector<double> read_accessor(const tinygltf::Model& m, int index, int components,
                                         const std::string& path, const std::string& what) {
  auto fail = [&](const std::string& why) -> void { throw InputError(path + ": " + what + ": " + why); };
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) fail("no such accessor");
  const tinygltf::Accessor& a = m.accessors[index];
  if (tinygltf::GetNumComponentsInType(a.type) != components)
    fail("expected " + std::to_string(components) + " components an element");
  if (a.sparse.isSparse) fail("sparse accessors are not supported");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) fail("accessor without data");
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) fail("buffer view without a buffer");
  const std::vector<unsigned char>& buf = m.buffers[v.buffer].data;
  const int size = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (size <= 0) fail("unknown component type");
  const std::size_t element = static_cast<std::size_t>(size) * components;
  const std::size_t stride = v.byteStride ? v.byteStride : element;
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && (start + (a.count - 1) * stride + element > v.byteOffset + v.byteLength ||
                      v.byteOffset + v.byteLength > buf.size() || stride < element))
    fail("the accessor runs past its buffer");
  std::vector<double> out(a.count * components);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = buf.data() + start + i * stride + c * size;
      double value = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); value = f; break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: value = p[0] / (a.normalized ? 255.0 : 1.0); break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: value = std::max(-1.0, static_cast<signed char>(p[0]) / (a.normalized ? 127.0 : 1.0)); break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t u; std::memcpy(&u, p, 2); value = u / (a.normalized ? 65535.0 : 1.0); break; }
        case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t u; std::memcpy(&u, p, 2); value = std::max(-1.0, u / (a.normalized ? 32767.0 : 1.0)); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p, 4); value = u; break; }
        default: fail("unsupported component type");
      }
      out[i * components + c] = value;
    }
  return out;
}

// One animated property of one node: keyframe times and values.
struct Channel {
  int node = -1;
  int path = 0;  // 0 translation, 1 rotation, 2 scale
  bool step = false;
  std::vector<double> times, values;
};
}  // namespace gltf_detail

// A skinned, animated body from a glTF 2.0 file.
class GltfBody {
 public:
  std::vector<Tri> triangles;
  Skin skin;                 // bind vertices in the mesh's space, influences
  double duration = 0;       // seconds, of the first animation
  double frame_rate = 0;     // keyframes a second of that animation (its densest sampler)
  BodyTransform transform;

  // One transform a joint at time t (seconds; clamped to the animation),
  // mapping bind vertices to the simulation's space.
  std::vector<JointTransform> joint_transforms(double t) const {
    using namespace gltf_detail;
    t = std::min(std::max(t, 0.0), duration);
    std::vector<std::array<double, 3>> tr = translation_, sc = scale_;
    std::vector<std::array<double, 4>> rot = rotation_;
    for (const Channel& c : channels_) sample(c, t, tr, rot, sc);
    std::vector<Mat4> global(parent_.size());
    std::vector<char> done(parent_.size(), 0);
    // Parents before children: walk up until a node whose global is known.
    for (std::size_t n = 0; n < parent_.size(); ++n) {
      std::vector<int> chain;
      for (int k = static_cast<int>(n); k >= 0 && !done[k]; k = parent_[k]) chain.push_back(k);
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const int k = *it;
        const Mat4 local = has_matrix_[k] ? matrix_[k] : mat_trs(tr[k], rot[k], sc[k]);
        global[k] = parent_[k] >= 0 ? mat_mul(global[parent_[k]], local) : local;
        done[k] = 1;
      }
    }
    const Mat4 world = world_transform();
    std::vector<JointTransform> out(joints_.size());
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const Mat4 m = mat_mul(world, mat_mul(global[joints_[j]], inverse_bind_[j]));
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col) out[j].m[row * 4 + col] = static_cast<float>(m[col * 4 + row]);
    }
    return out;
  }

  // The body at time t, skinned on the host.
  std::vector<Vec3> vertices_at(double t) const { return skin_on_host(skin, joint_transforms(t)); }

  // Reads `path` (.gltf or .glb). Throws InputError naming the file when it
  // cannot be parsed, or has no skinned mesh or no animation.
  static GltfBody read(const std::string& path, const BodyTransform& transform = {}) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path + ": no such file");
    const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return parse(data, path, transform);
  }

  static GltfBody parse(const std::string& data, const std::string& path, const BodyTransform& transform = {}) {
    using namespace gltf_detail;
    auto fail = [&](const std::string& why) -> void { throw InputError(path + ": " + why); };
    tinygltf::Model m;
    tinygltf::TinyGLTF loader;
    // Textures are not needed: skip decoding images.
    loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*,
                             int, void*) { return true; },
                          nullptr);
    std::string err, warn;
    const bool binary = data.compare(0, 4, "glTF") == 0;
    const std::string base = std::filesystem::path(path).parent_path().string();
    const bool ok = binary ? loader.LoadBinaryFromMemory(&m, &err, &warn,
                                                         reinterpret_cast<const unsigned char*>(data.data()),
                                                         static_cast<unsigned>(data.size()), base)
                           : loader.LoadASCIIFromString(&m, &err, &warn, data.data(),
                                                        static_cast<unsigned>(data.size()), base);
    if (!ok) fail("not a readable glTF file: " + (err.empty() ? warn : err));
    GltfBody body;
    body.transform = transform;
    if (!(transform.scale > 0.f) || !std::isfinite(transform.scale) || !is_finite(transform.offset))
      fail("the body transform needs a positive scale and a finite offset");
    // The first node with a mesh and a skin.
    int node = -1;
    for (int n = 0; n < static_cast<int>(m.nodes.size()) && node < 0; ++n)
      if (m.nodes[n].mesh >= 0 && m.nodes[n].skin >= 0) node = n;
    if (node < 0) fail("no skinned mesh (a node with both a mesh and a skin)");
    if (m.nodes[node].mesh >= static_cast<int>(m.meshes.size()) || m.nodes[node].skin >= static_cast<int>(m.skins.size()))
      fail("a node refers to a missing mesh or skin");
    if (m.animations.empty()) fail("no animation");
    const tinygltf::Skin& skin = m.skins[m.nodes[node].skin];
    const int num_joints = static_cast<int>(skin.joints.size());
    if (num_joints == 0) fail("the skin has no joints");
    for (int j : skin.joints)
      if (j < 0 || j >= static_cast<int>(m.nodes.size())) fail("the skin names a missing joint node");
    body.skin.num_joints = num_joints;
    for (const tinygltf::Primitive& prim : m.meshes[m.nodes[node].mesh].primitives) {
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) fail("only triangle primitives are supported");
      auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        if (it == prim.attributes.end()) fail(std::string("a primitive has no ") + name);
        return it->second;
      };
      const std::vector<double> pos = read_accessor(m, attribute("POSITION"), 3, path, "POSITION");
      const std::vector<double> joints = read_accessor(m, attribute("JOINTS_0"), 4, path, "JOINTS_0");
      const std::vector<double> weights = read_accessor(m, attribute("WEIGHTS_0"), 4, path, "WEIGHTS_0");
      const std::size_t nv = pos.size() / 3, first = body.skin.bind_vertices.size();
      if (joints.size() != 4 * nv || weights.size() != 4 * nv) fail("JOINTS_0 or WEIGHTS_0 has another count than POSITION");
      for (std::size_t i = 0; i < nv; ++i) {
        body.skin.bind_vertices.push_back(
            {static_cast<float>(pos[3 * i]), static_cast<float>(pos[3 * i + 1]), static_cast<float>(pos[3 * i + 2])});
        SkinInfluence s{};
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += weights[4 * i + k];
        if (!(sum > 0)) fail("vertex " + std::to_string(first + i) + " has no skin weight");
        for (int k = 0; k < 4; ++k) {
          const double j = joints[4 * i + k];
          s.joint[k] = j >= 0 && j < num_joints ? static_cast<int>(j) : -1;
          s.weight[k] = static_cast<float>(weights[4 * i + k] / sum);  // exporters leave rounding: renormalize
          if (s.weight[k] != 0.f && s.joint[k] < 0)
            fail("vertex " + std::to_string(first + i) + " names joint " + std::to_string(j) + " of " +
                 std::to_string(num_joints));
          if (s.weight[k] == 0.f) s.joint[k] = 0;
        }
        body.skin.influences.push_back(s);
      }
      std::vector<double> index;
      if (prim.indices >= 0) {
        index = read_accessor(m, prim.indices, 1, path, "indices");
      } else {
        for (std::size_t i = 0; i < nv; ++i) index.push_back(static_cast<double>(i));
      }
      if (index.size() % 3) fail("a primitive's index count is not a multiple of 3");
      for (std::size_t i = 0; i < index.size(); i += 3) {
        for (int k = 0; k < 3; ++k)
          if (!(index[i + k] >= 0 && index[i + k] < static_cast<double>(nv)))
            fail("triangle " + std::to_string(body.triangles.size()) + " has an index out of range");
        body.triangles.push_back({static_cast<int>(first + index[i]), static_cast<int>(first + index[i + 1]),
                                  static_cast<int>(first + index[i + 2])});
      }
    }
    if (body.skin.bind_vertices.empty()) fail("the skinned mesh has no vertices");
    // Inverse bind matrices (identity where absent).
    body.inverse_bind_.assign(num_joints, mat_identity());
    if (skin.inverseBindMatrices >= 0) {
      const std::vector<double> ibm = read_accessor(m, skin.inverseBindMatrices, 16, path, "inverseBindMatrices");
      if (ibm.size() != 16 * static_cast<std::size_t>(num_joints)) fail("inverseBindMatrices has the wrong count");
      for (int j = 0; j < num_joints; ++j) std::copy(ibm.begin() + 16 * j, ibm.begin() + 16 * (j + 1), body.inverse_bind_[j].begin());
    }
    body.joints_ = skin.joints;
    // The node tree: parents, rest transforms.
    const std::size_t nn = m.nodes.size();
    body.parent_.assign(nn, -1);
    for (std::size_t n = 0; n < nn; ++n)
      for (int c : m.nodes[n].children) {
        if (c < 0 || c >= static_cast<int>(nn) || body.parent_[c] >= 0 || c == static_cast<int>(n))
          fail("the node tree is malformed at node " + std::to_string(n));
        body.parent_[c] = static_cast<int>(n);
      }
    for (std::size_t n = 0; n < nn; ++n) {  // no cycles
      std::size_t steps = 0;
      for (int k = static_cast<int>(n); k >= 0; k = body.parent_[k])
        if (++steps > nn) fail("the node tree has a cycle through node " + std::to_string(n));
    }
    body.translation_.assign(nn, {0, 0, 0});
    body.rotation_.assign(nn, {0, 0, 0, 1});
    body.scale_.assign(nn, {1, 1, 1});
    body.has_matrix_.assign(nn, 0);
    body.matrix_.assign(nn, mat_identity());
    for (std::size_t n = 0; n < nn; ++n) {
      const tinygltf::Node& nd = m.nodes[n];
      if (nd.matrix.size() == 16) {
        body.has_matrix_[n] = 1;
        std::copy(nd.matrix.begin(), nd.matrix.end(), body.matrix_[n].begin());
      }
      if (nd.translation.size() == 3) std::copy(nd.translation.begin(), nd.translation.end(), body.translation_[n].begin());
      if (nd.rotation.size() == 4) std::copy(nd.rotation.begin(), nd.rotation.end(), body.rotation_[n].begin());
      if (nd.scale.size() == 3) std::copy(nd.scale.begin(), nd.scale.end(), body.scale_[n].begin());
    }
    // The first animation's channels on node transforms.
    const tinygltf::Animation& anim = m.animations[0];
    double min_step = 0;
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      Channel c;
      c.node = ch.target_node;
      if (c.node < 0 || c.node >= static_cast<int>(nn)) fail("an animation channel targets a missing node");
      if (ch.target_path == "translation") c.path = 0;
      else if (ch.target_path == "rotation") c.path = 1;
      else if (ch.target_path == "scale") c.path = 2;
      else continue;  // morph weights do not move the skeleton
      if (body.has_matrix_[c.node]) fail("an animation targets node " + std::to_string(c.node) + ", which has a matrix");
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size())) fail("a channel names a missing sampler");
      const tinygltf::AnimationSampler& s = anim.samplers[ch.sampler];
      if (s.interpolation == "CUBICSPLINE") fail("CUBICSPLINE animation is not supported");
      c.step = s.interpolation == "STEP";
      c.times = read_accessor(m, s.input, 1, path, "animation input");
      c.values = read_accessor(m, s.output, c.path == 1 ? 4 : 3, path, "animation output");
      if (c.times.empty() || c.values.size() != c.times.size() * (c.path == 1 ? 4 : 3))
        fail("an animation sampler has mismatched input and output counts");
      for (std::size_t i = 0; i < c.times.size(); ++i) {
        if (!std::isfinite(c.times[i]) || (i > 0 && !(c.times[i] > c.times[i - 1])))
          fail("animation keyframe times must increase");
        if (i > 0 && (min_step == 0 || c.times[i] - c.times[i - 1] < min_step)) min_step = c.times[i] - c.times[i - 1];
      }
      for (double v : c.values)
        if (!std::isfinite(v)) fail("an animation value is NaN or Inf");
      body.duration = std::max(body.duration, c.times.back());
      body.channels_.push_back(std::move(c));
    }
    if (body.channels_.empty()) fail("the animation moves no node");
    body.frame_rate = min_step > 0 ? 1.0 / min_step : 0.0;
    return body;
  }

 private:
  // BodyTransform::apply as a matrix (it is affine): its columns are the
  // images of the unit vectors, less that of the origin.
  gltf_detail::Mat4 world_transform() const {
    gltf_detail::Mat4 w = gltf_detail::mat_identity();
    const Vec3 o = transform.apply({0.f, 0.f, 0.f});
    const Vec3 axes[3] = {transform.apply({1.f, 0.f, 0.f}) - o, transform.apply({0.f, 1.f, 0.f}) - o,
                          transform.apply({0.f, 0.f, 1.f}) - o};
    for (int c = 0; c < 3; ++c) {
      w[4 * c] = axes[c].x;
      w[4 * c + 1] = axes[c].y;
      w[4 * c + 2] = axes[c].z;
    }
    w[12] = o.x;
    w[13] = o.y;
    w[14] = o.z;
    return w;
  }

  static void sample(const gltf_detail::Channel& c, double t, std::vector<std::array<double, 3>>& tr,
                     std::vector<std::array<double, 4>>& rot, std::vector<std::array<double, 3>>& sc) {
    const int n = c.path == 1 ? 4 : 3;
    std::size_t i = 0;
    while (i + 1 < c.times.size() && c.times[i + 1] <= t) ++i;
    const std::size_t j = std::min(i + 1, c.times.size() - 1);
    double u = 0;
    if (!c.step && j != i && t > c.times[i]) u = (t - c.times[i]) / (c.times[j] - c.times[i]);
    const double* a = &c.values[i * n];
    const double* b = &c.values[j * n];
    double v[4];
    if (c.path == 1) {  // spherical interpolation of unit quaternions
      double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
      const double sign = d < 0 ? -1.0 : 1.0;
      d *= sign;
      double wa = 1 - u, wb = u;
      if (d < 0.9995) {
        const double theta = std::acos(std::min(1.0, d));
        wa = std::sin((1 - u) * theta) / std::sin(theta);
        wb = std::sin(u * theta) / std::sin(theta);
      }
      for (int k = 0; k < 4; ++k) v[k] = wa * a[k] + sign * wb * b[k];
      rot[c.node] = {v[0], v[1], v[2], v[3]};
    } else {
      for (int k = 0; k < 3; ++k) v[k] = (1 - u) * a[k] + u * b[k];
      (c.path == 0 ? tr : sc)[c.node] = {v[0], v[1], v[2]};
    }
  }

  std::vector<int> joints_, parent_;
  std::vector<gltf_detail::Mat4> inverse_bind_, matrix_;
  std::vector<char> has_matrix_;
  std::vector<std::array<double, 3>> translation_, scale_;
  std::vector<std::array<double, 4>> rotation_;
  std::vector<gltf_detail::Channel> channels_;
};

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
