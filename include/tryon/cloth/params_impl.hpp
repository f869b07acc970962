// Out-of-line members of params.hpp (header-only, inline).
#pragma once

#include <cmath>
#include <string>

#include "tryon/cloth/params.hpp"
#include "tryon/error.hpp"

namespace tryon {

inline Material Material::by_name(const std::string& name) {
  if (name == "cotton") return cotton();
  if (name == "silk") return silk();
  if (name == "denim") return denim();
  throw InputError("tryon: unknown material preset '" + name + "' (known: cotton, silk, denim)");
}

inline FramePath frame_path_by_name(const std::string& name) {
  if (name == "automatic") return FramePath::automatic;
  if (name == "multi_kernel") return FramePath::multi_kernel;
  if (name == "fused") return FramePath::fused;
  throw InputError("tryon: unknown frame path '" + name + "' (known: automatic, multi_kernel, fused)");
}
inline const char* frame_path_name(FramePath p) {
  return p == FramePath::fused ? "fused" : p == FramePath::multi_kernel ? "multi_kernel" : "automatic";
}

inline Solver solver_by_name(const std::string& name) {
  if (name == "gauss_seidel") return Solver::gauss_seidel;
  if (name == "jacobi") return Solver::jacobi;
  throw InputError("tryon: unknown solver '" + name + "' (known: gauss_seidel, jacobi)");
}
inline const char* solver_name(Solver s) { return s == Solver::jacobi ? "jacobi" : "gauss_seidel"; }

inline float SimParams::relaxation_in_effect() const {
  if (relaxation > 0.f) return relaxation;
  return solver == Solver::jacobi ? kJacobiRelaxation : 1.f;
}

inline QuerySchedule SimParams::query_schedule_asked() const {
  const QuerySchedule solvers = solver == Solver::jacobi ? kJacobiQuerySchedule : kGaussSeidelQuerySchedule;
  return {refresh_lead >= 0 ? refresh_lead : solvers.refresh_lead,
          first_query_lag >= 0 ? first_query_lag : solvers.first_query_lag};
}

inline void SimParams::validate() const {
  auto fail = [](const std::string& what) { throw InputError("tryon::SimParams: " + what); };
  if (!(frame_dt > 0.f) || !std::isfinite(frame_dt)) fail("frame_dt must be positive and finite");
  if (iterations < 1 || iterations > 10000) fail("iterations must be in [1, 10000], got " + std::to_string(iterations));
  if (!(thickness > 0.f) || !std::isfinite(thickness)) fail("thickness must be positive and finite");
  if (!(collision_radius >= thickness) || !std::isfinite(collision_radius))
    fail("collision_radius must be finite and at least the thickness");
  if (!(friction_static >= 0.f) || !(friction_kinetic >= 0.f)) fail("friction coefficients must be non-negative");
  if (!(relaxation == 0.f || (relaxation > 0.f && relaxation < 2.f)))
    fail("relaxation must be in (0, 2), or 0 for the solver's default");
  if (solver != Solver::gauss_seidel && solver != Solver::jacobi) fail("unknown solver");
  if (face_collisions && frame_path == FramePath::fused)
    fail("face_collisions runs on the multi-kernel path only: frame_path must be automatic or multi_kernel, not fused");
  if (!is_finite(gravity)) fail("gravity must be finite");
  if (contact_refreshes < 0 || contact_refreshes > 10000)
    fail("contact_refreshes must be in [0, 10000], got " + std::to_string(contact_refreshes));
  if (refresh_lead < -1 || refresh_lead > 10000)
    fail("refresh_lead must be in [0, 10000], or -1 for the solver's, got " + std::to_string(refresh_lead));
  if (first_query_lag < -1 || first_query_lag > 10000)
    fail("first_query_lag must be in [0, 10000], or -1 for the solver's, got " + std::to_string(first_query_lag));
  if (dbvh_rebuild_interval < 1 || sbvh_rebuild_interval < 1) fail("BVH rebuild intervals must be at least 1");
  const Material& m = material;
  if (!(m.density > 0.f)) fail("material density must be positive");
  for (float s : {m.stretch_stiffness, m.shear_stiffness, m.bend_stiffness, m.seam_stiffness})
    if (!(s >= 0.f && s <= 1.f)) fail("material stiffness values must be in [0, 1]");
  for (float c : {m.stretch_compliance, m.shear_compliance, m.bend_compliance, m.seam_compliance})
    if (!(c >= 0.f) || !std::isfinite(c)) fail("material compliance values must be non-negative and finite");
  if (!(m.damping >= 0.f) || !std::isfinite(m.damping)) fail("material damping must be non-negative");
}

}  // namespace tryon
