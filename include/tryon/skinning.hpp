// Linear-blend skinning, written once for every backend: a body given as a
// bind-pose mesh, up to four joint influences a vertex, and one affine
// transform a joint per frame. Simulator::step_skinned runs it on the
// simulator's backend, so a GPU simulation receives only the joint transforms.
#pragma once

#include <string>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/math.hpp"

namespace tryon {

// An affine map, row-major 3 x 4: p' = [m0 m1 m2] p + m3 (each row of the
// rotation-scale part, then the translation in the fourth column).
struct JointTransform {
  float m[12];
  static JointTransform identity() { return {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}}; }
};

TRYON_INLINE Vec3 transform_point(const JointTransform& t, Vec3 p) {
  const float* m = t.m;
  return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
          m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
}

struct SkinInfluence {
  int joint[4];
  float weight[4];  // sum to 1 (checked when the skin is given)
};

struct Skin {
  std::vector<Vec3> bind_vertices;        // the mesh the joints' inverse binds refer to
  std::vector<SkinInfluence> influences;  // one a bind vertex
  int num_joints = 0;
  bool empty() const { return bind_vertices.empty(); }
};

// Per body vertex: the weighted sum of its joints' transforms applied to it.
struct SkinVertices {
  const Vec3* bind;
  const SkinInfluence* influences;
  const JointTransform* joints;
  Vec3* out;
  TRYON_HD void operator()(int i) const {
    const Vec3 p = bind[i];
    const SkinInfluence& s = influences[i];
    Vec3 q{0.f, 0.f, 0.f};
    for (int k = 0; k < 4; ++k)
      if (s.weight[k] != 0.f) q += s.weight[k] * transform_point(joints[s.joint[k]], p);
    out[i] = q;
  }
};

// Checks a skin: one influence a vertex, joints in range, weights finite,
// non-negative and summing to 1 within 1e-3. `what` names it in errors.
inline void validate_skin(const Skin& skin, const std::string& what) {
  if (skin.influences.size() != skin.bind_vertices.size())
    throw InputError(what + ": the skin has " + std::to_string(skin.influences.size()) + " influences for " +
                     std::to_string(skin.bind_vertices.size()) + " vertices");
  if (skin.num_joints < 1) throw InputError(what + ": the skin has no joints");
  for (std::size_t i = 0; i < skin.influences.size(); ++i) {
    const SkinInfluence& s = skin.influences[i];
    float sum = 0.f;
    for (int k = 0; k < 4; ++k) {
      if (!(s.weight[k] >= 0.f) || !is_finite(s.weight[k]))
        throw InputError(what + ": vertex " + std::to_string(i) + " has a negative or non-finite weight");
      if (s.weight[k] != 0.f && (s.joint[k] < 0 || s.joint[k] >= skin.num_joints))
        throw InputError(what + ": vertex " + std::to_string(i) + " names joint " + std::to_string(s.joint[k]) +
                         " of " + std::to_string(skin.num_joints));
      sum += s.weight[k];
    }
    if (!(sum > 0.999f && sum < 1.001f))
      throw InputError(what + ": the weights of vertex " + std::to_string(i) + " sum to " + std::to_string(sum));
  }
}

inline void validate_joint_transforms(const std::vector<JointTransform>& joints, int num_joints,
                                      const std::string& what) {
  if (static_cast<int>(joints.size()) != num_joints)
    throw InputError(what + ": " + std::to_string(joints.size()) + " joint transforms for a skin of " +
                     std::to_string(num_joints) + " joints");
  for (std::size_t j = 0; j < joints.size(); ++j)
    for (float v : joints[j].m)
      if (!is_finite(v)) throw InputError(what + ": joint transform " + std::to_string(j) + " is NaN or Inf");
}

// The skinned vertices on the host (for output and for checks).
inline std::vector<Vec3> skin_on_host(const Skin& skin, const std::vector<JointTransform>& joints) {
  validate_joint_transforms(joints, skin.num_joints, "skin_on_host");
  std::vector<Vec3> out(skin.bind_vertices.size());
  const SkinVertices f{skin.bind_vertices.data(), skin.influences.data(), joints.data(), out.data()};
  for (int i = 0; i < static_cast<int>(out.size()); ++i) f(i);
  return out;
}

}  // namespace tryon
