// Parameters of the simulation and the material presets.
#pragma once

#include <string>

#include "tryon/math.hpp"

namespace tryon {

// Stiffness per constraint type: stretch (mesh edges), shear (the edges that
// are quad diagonals), bend (the two vertices opposite each interior edge) and
// seam (stitches, zero rest length). `*_stiffness` (0..1, per iteration) is used
// by the position-Verlet integrator; `*_compliance` (m/N, the inverse
// stiffness) by XPBD, whose stiffness does not depend on the iteration count.
struct Material {
  std::string name = "cotton";
  float density = 0.15f;  // kg per m^2 of cloth
  float stretch_stiffness = 1.0f;
  float shear_stiffness = 0.8f;
  float bend_stiffness = 0.05f;
  float stretch_compliance = 1e-8f;
  float shear_compliance = 1e-7f;
  float bend_compliance = 1e-4f;
  float seam_stiffness = 1.0f;
  float seam_compliance = 0.f;
  float damping = 0.5f;  // 1/s: the share of velocity removed per second (approximately)

  static Material cotton() { return Material{}; }
  static Material silk() {
    Material m;
    m.name = "silk";
    m.density = 0.08f;
    m.shear_stiffness = 0.5f;
    m.shear_compliance = 1e-6f;
    m.bend_stiffness = 0.01f;
    m.bend_compliance = 1e-3f;
    return m;
  }
  static Material denim() {
    Material m;
    m.name = "denim";
    m.density = 0.4f;
    m.shear_stiffness = 1.0f;
    m.shear_compliance = 1e-8f;
    m.bend_stiffness = 0.3f;
    m.bend_compliance = 1e-5f;
    return m;
  }
  static Material by_name(const std::string& name);
};

// How a GPU backend runs a frame's cloth stages (the CPU backend has one way;
// there, `fused` is an error). docs/gpu-fast-path.md has the details.
//  - multi_kernel: a kernel launch per stage, the whole frame captured into
//    a CUDA graph; any garment size.
//  - fused: the cloth stages of a frame in one kernel: a single garment on
//    one thread-block cluster (any size); in a BatchSimulator one thread
//    block a pair, the positions in shared memory (garments of up to about
//    19K vertices on an H100; a batch asked to fuse a larger one throws).
//  - automatic: multi_kernel for single garments (faster than the cluster
//    at every size measured on an H100), fused for batches whose garments
//    fit, else multi_kernel.
enum class FramePath { automatic, multi_kernel, fused };

// How the iterations solve the constraints (docs/solvers.md):
//  - gauss_seidel: the constraints in colours (no two of a colour share a
//    vertex), one colour after the other; converges fastest per iteration,
//    but a substep is a stage per colour (16 for a garment with bending).
//  - jacobi: every constraint, then every vertex, at once from the last
//    substep's positions, each vertex's constraint steps averaged
//    (JacobiSubstep); a substep is two stages, so a frame has about a
//    seventh of Gauss-Seidel's.
enum class Solver { gauss_seidel, jacobi };
// Jacobi's default relaxation (measured in docs/solvers.md).
constexpr float kJacobiRelaxation = 1.5f;
// The contact queries' schedule that SimParams' automatic refresh_lead and
// first_query_lag (-1) take, by solver (docs/solvers.md): Gauss-Seidel's
// gives the results of 0 and 0, to the bit; Jacobi's the fastest measured
// on a GPU that kept the cloth out of the body as well as 0 and 0 did on
// the shipped scenes (a Jacobi lead costs quality, so it has none).
struct QuerySchedule {
  int refresh_lead, first_query_lag;
};
constexpr QuerySchedule kGaussSeidelQuerySchedule{0, 1};
constexpr QuerySchedule kJacobiQuerySchedule{0, 8};

struct SimParams {
  float frame_dt = 0.04f;  // seconds between body frames
  int iterations = 25;     // iterations of the static simulation per frame (each is a substep)
  Vec3 gravity{0.f, -9.81f, 0.f};
  float thickness = 0.004f;        // cloth-body separation kept by collision handling (m)
  float collision_radius = 0.02f;  // search radius for body contacts (m); at least the thickness
  float friction_static = 0.4f;
  float friction_kinetic = 0.3f;
  Solver solver = Solver::gauss_seidel;
  // Over-relaxation of the constraint steps, in (0, 2): Gauss-Seidel's per
  // colour; Jacobi's scales the averaged step (0: the solver's default, 1
  // for Gauss-Seidel, kJacobiRelaxation for Jacobi).
  float relaxation = 0.f;
  // Times the contact candidates are found again during a frame's iterations
  // (before the last one, and evenly spaced back from it; at most
  // iterations - 1): a nearest-triangle query a vertex each.
  int contact_refreshes = 2;
  // How many iterations before the one it is for a refresh's queries start
  // (0: in the iteration just before it). A GPU answers them on a second
  // stream beside those iterations, off the frame's critical path; the
  // walk then covers the motion since. At most what the iterations from
  // the frame's start, or from the refresh before, allow (more is an
  // InputError from the Simulator). -1: the solver's (QuerySchedule),
  // shortened to what the iterations allow. The fused paths, which have
  // no second stream, answer the queries where they start, with the same
  // results; docs/solvers.md has what it gains and costs.
  int refresh_lead = -1;
  // How many of a frame's first iterations run beside its first contact
  // query (0: none; the query comes first). The last stage of iteration
  // first_query_lag - 1, with its collision, takes the query's answers;
  // the collisions before it use last frame's candidates, walked (so 1
  // gives the results of 0, with only the first iteration's constraint
  // stages beside the query). The query is the same; it leaves the
  // frame's critical path on a GPU (a second stream). At most the
  // iterations before the first refresh starts (more is an InputError from
  // the Simulator). -1: the solver's (QuerySchedule), shortened to what
  // the lead and the iterations allow. The fused paths answer it where it
  // starts, as refresh_lead's; docs/solvers.md has what it gains and costs.
  int first_query_lag = -1;
  bool feature_points = true;  // the method's local driving; off only to measure its effect
  // Keep each cloth triangle's centroid and each edge's midpoint out of the
  // body too, not only the vertices: a thin or sharp body part (a hand, an
  // elbow) that comes up between the vertices would thread the cloth and
  // drag it (FaceCollide). Two more stages a substep, on the multi-kernel
  // path only (frame_path fused is an error; a batch runs pair by pair);
  // off by default (docs/scenes.md has what it gains and costs).
  bool face_collisions = false;
  // Long-range attachments: each free vertex stays within its rest path
  // length of the nearest pinned or attached vertex (no effect without any).
  bool long_range_attachments = true;
  // 1: rebuild the BVH every frame; N: rebuild every N frames and refit in
  // between (the body's topology is fixed, so a refit is always valid; it only
  // loosens the tree as the body moves). On the CPU a refit of 10K triangles
  // took a quarter of a build (bench/README.md).
  int dbvh_rebuild_interval = 10;
  int sbvh_rebuild_interval = 10;
  // A garment that starts inside the body is an error unless this is set; then
  // its inside vertices are pushed out at construction.
  bool resolve_initial_penetration = false;
  FramePath frame_path = FramePath::automatic;
  Material material;

  void validate() const;
  float relaxation_in_effect() const;
  // refresh_lead and first_query_lag, the solver's where they are -1 (the
  // frame shortens those to what its iterations allow).
  QuerySchedule query_schedule_asked() const;
};

}  // namespace tryon
