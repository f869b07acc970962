// Integrator policies: how a substep predicts positions and how strongly a
// violated constraint is corrected. Both are stateless host/device functions.
#pragma once

#include "tryon/math.hpp"

namespace tryon {

// The method's position Verlet with damping. Constraint stiffness is a
// per-iteration factor in [0, 1], so its effect depends on the iteration count.
struct Verlet {
  static constexpr const char* name = "verlet";
  TRYON_HD static Vec3 predict(Vec3 x, Vec3 x_prev, Vec3 gravity, float h, float velocity_keep) {
    return x + (x - x_prev) * velocity_keep + gravity * (h * h);
  }
  // Lagrange-multiplier step for violation C and generalized inverse mass w_sum.
  TRYON_HD static float correction(float C, float w_sum, float stiffness, float /*compliance*/, float /*h*/) {
    return -stiffness * C / w_sum;
  }
};

// XPBD (Macklin et al. 2016) with one constraint pass per substep: compliance
// alpha (inverse stiffness, m/N) enters as alpha / h^2, so the material
// behaves the same whatever the iteration count.
struct Xpbd {
  static constexpr const char* name = "xpbd";
  TRYON_HD static Vec3 predict(Vec3 x, Vec3 x_prev, Vec3 gravity, float h, float velocity_keep) {
    return x + (x - x_prev) * velocity_keep + gravity * (h * h);
  }
  TRYON_HD static float correction(float C, float w_sum, float /*stiffness*/, float compliance, float h) {
    return -C / (w_sum + compliance / (h * h));
  }
};

}  // namespace tryon
