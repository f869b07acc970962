// Simulator<Backend, Integrator, BVH>: a garment on a moving body, after
// "GPU-based Real-time Cloth Simulation for Virtual Try-on" (Su et al.).
//
// The order of one frame, step(body at pose k), written down once (the
// stages as per-element functions in tryon/cloth/frame.hpp):
//   1. D-BVH    boxes swept by each body triangle from pose k-1 to pose k,
//               inflated by the thickness; rebuilt or refitted.
//   2. S-BVH    normals and boxes of the body at pose k; rebuilt or refitted.
//   3. Feature  cloth vertices inside a swept prism are carried by the
//      points   triangle that hits them (Eq. 1 and Eq. 2; FeaturePoints);
//               attached vertices placed on the body (PlaceAttachments).
//   4. Contact  each cloth vertex's nearest triangle within the collision
//               radius and its motion; a feature point's, as far as its
//               previous candidate (ContactCandidates).
//   5. Iterations, `iterations` times, each a substep of frame_dt/iterations:
//               a. Integrate: Verlet prediction; pins and attachments placed.
//               b. ProjectColour, one constraint colour after the other:
//                  coloured Gauss-Seidel over stretch, shear, bend and seam
//                  constraints.
//               c. TetherCollide, per vertex: the long-range attachment
//                  where the garment has pinned or attached vertices, then
//                  Collide: walk the candidate to the nearest triangle
//                  around it (where it ends inside, the S-BVH's nearest
//                  triangle decides), push out to the thickness, friction.
//               The candidates of step 4 are found again
//               `contact_refreshes` times: before the last iteration, and
//               at even spacing back from it.
// On a GPU backend the whole frame is one CUDA graph launch (captured the
// second time a frame of its kind runs), and steps 3 to 5 run either as a
// kernel per stage or fused into one kernel (SimParams::frame_path).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "tryon/bvh/lbvh.hpp"
#include "tryon/cloth/frame.hpp"
#include "tryon/cloth/integrators.hpp"
#include "tryon/cloth/kernels.hpp"
#include "tryon/cloth/model.hpp"
#include "tryon/cloth/params_impl.hpp"
#include "tryon/error.hpp"
#include "tryon/skinning.hpp"

namespace tryon {

using MatrixX3f = Eigen::Matrix<float, Eigen::Dynamic, 3>;
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3>;

// What the caller gives: the garment's start shape and its options.
struct Garment {
  MatrixX3f positions;       // start shape, N x 3
  MatrixX3i triangles;       // M x 3
  MatrixX3f rest_positions;  // rest shape (rest lengths); empty: the start shape
  std::vector<Stitch> stitches;
  std::vector<int> pinned;                 // vertices held at their start positions
  std::vector<Attachment> attachments;     // vertices bound to body triangles
};

struct Body {
  MatrixX3f rest_vertices;  // the pose that the garment starts on
  MatrixX3i triangles;      // fixed from then on; both empty: no body
  Skin skin;                // optional: lets step_skinned pose the body on the backend
};

// Vec3/Tri lists to Eigen.
inline MatrixX3f to_matrix(const std::vector<Vec3>& v) {
  MatrixX3f m(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) << v[i].x, v[i].y, v[i].z;
  return m;
}
inline MatrixX3i to_matrix(const std::vector<Tri>& t) {
  MatrixX3i m(static_cast<Eigen::Index>(t.size()), 3);
  for (std::size_t i = 0; i < t.size(); ++i) m.row(static_cast<Eigen::Index>(i)) << t[i].a, t[i].b, t[i].c;
  return m;
}

// A frame's stage times run from the frame's start to its end in two
// branches: the D-BVH then the feature points, beside the S-BVH (with the
// body's normals); the iterations start once both have ended. On a GPU the
// branches run at the same time, so total_ms is less than the sum; on the
// CPU they run one after the other. On the fused path the feature points
// are timed with the iterations.
struct FrameStats {
  int frame = 0;
  double dbvh_ms = 0, feature_points_ms = 0, sbvh_ms = 0, iterations_ms = 0, total_ms = 0;
  int feature_points = 0;  // cloth vertices driven by the body this frame
  int contacts = 0;        // cloth vertices in contact after the last iteration
  int dbvh_depth = 0, sbvh_depth = 0;
  int bvh_non_finite = 0;  // body triangles with NaN/Inf boxes (0 unless input was bad)
};

struct QualityMetrics {
  int vertices = 0;
  int inside = 0;             // cloth vertices inside the body
  double max_depth = 0;       // deepest penetration (m)
  double mean_depth = 0;      // mean over the inside vertices (m)
  double max_strain = 0, mean_strain = 0;  // |l - l0| / l0 over the mesh edges (stretch and shear)
  double strain_p50 = 0, strain_p99 = 0;   // median and 99th percentile of the same
  double max_seam_gap = 0;    // largest stitch distance (m)
  bool finite = true;         // no NaN or Inf in the positions
  double kinetic_energy = 0;  // from the last substep's motion (J)
  double max_speed = 0;       // fastest cloth vertex in the last substep (m/s): the explosion check
};

// Eigen to Vec3/Tri, checking shapes.
inline std::vector<Vec3> to_vec3(const MatrixX3f& m) {
  std::vector<Vec3> out(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) out[i] = {m(i, 0), m(i, 1), m(i, 2)};
  return out;
}
inline std::vector<Tri> to_tris(const MatrixX3i& m) {
  std::vector<Tri> out(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) out[i] = {m(i, 0), m(i, 1), m(i, 2)};
  return out;
}

namespace sim_detail {
// Byte for byte: equal bytes are equal values (padding that differs only
// keeps two inputs or tables apart, which costs time or memory, not results).
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}
template <class Scalar>
bool same_bytes(const Eigen::Matrix<Scalar, Eigen::Dynamic, 3>& a, const Eigen::Matrix<Scalar, Eigen::Dynamic, 3>& b) {
  return a.rows() == b.rows() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(Scalar)) == 0);
}
inline bool same_input(const Garment& a, const Garment& b) {
  return same_bytes(a.positions, b.positions) && same_bytes(a.triangles, b.triangles) &&
         same_bytes(a.rest_positions, b.rest_positions) && same_bytes(a.stitches, b.stitches) &&
         same_bytes(a.pinned, b.pinned) && same_bytes(a.attachments, b.attachments);
}
inline bool same_input(const Body& a, const Body& b) {
  return same_bytes(a.rest_vertices, b.rest_vertices) && same_bytes(a.triangles, b.triangles) &&
         same_bytes(a.skin.bind_vertices, b.skin.bind_vertices) && same_bytes(a.skin.influences, b.skin.influences) &&
         a.skin.num_joints == b.skin.num_joints;
}

// Pushes vertices that start inside the body out to the thickness.
template <class View>
struct ResolveInside {
  Vec3* x;
  Vec3* x_prev;
  BodyView body;
  View sbvh;
  float thickness;
  int* moved;
  TRYON_HD void operator()(int i) const {
    const BodyContact c = body_contact(body, sbvh, x[i], FLT_MAX);
    moved[i] = 0;
    if (c.tri >= 0 && c.distance < 0.f) {
      x[i] = c.point + c.normal * thickness;
      x_prev[i] = x[i];
      moved[i] = 1;
    }
  }
};

// The FrameCounts of one garment, or of each of a batch's, in one
// reduction over all their vertices (Backend::reduce_segments).
template <class Backend>
class MarkCounter {
 public:
  void set(Backend& backend, const std::vector<GarmentMarks>& garments, const std::vector<int>& vertices) {
    backend_ = &backend;
    std::vector<int> offsets(1, 0);
    for (int n : vertices) {
      // The offsets are ints, as the vertex indices are.
      if (n > std::numeric_limits<int>::max() - offsets.back())
        throw InputError("the counts of " + std::to_string(vertices.size()) +
                         " garments: more than 2^31 - 1 vertices in all");
      offsets.push_back(offsets.back() + n);
    }
    largest_ = vertices.empty() ? 0 : *std::max_element(vertices.begin(), vertices.end());
    garments_.upload(garments);
    offsets_.upload(offsets);
    out_.resize(garments.size());
  }
  // Synchronizes with the backend.
  std::vector<FrameCounts> count() {
    const int segments = static_cast<int>(out_.size());
    backend_->reduce_segments(offsets_.data(), segments, largest_, CountMarks{garments_.data()}, FrameCounts{0, 0},
                              AddFrameCounts{}, out_.data());
    return out_.to_host();
  }

 private:
  Backend* backend_ = nullptr;
  typename Backend::template Buffer<GarmentMarks> garments_;
  typename Backend::template Buffer<int> offsets_;
  typename Backend::template Buffer<FrameCounts> out_;
  int largest_ = 0;
};
}  // namespace sim_detail

template <class Backend, class Integrator, template <class> class BVH>
class BatchSimulator;

template <class Backend, class Integrator = Verlet, template <class> class BVH = Lbvh>
class Simulator {
 public:
  template <class T>
  using Buffer = typename Backend::template Buffer<T>;
  using BvhType = BVH<Backend>;
  using View = typename BvhType::View;
  using FusedProgram = FusedFrame<Integrator, View, typename BvhType::Refit>;

  Simulator(const Garment& garment, const Body& body, const SimParams& params)
      : Simulator(garment, body, params, nullptr) {}
  // On a backend that the caller owns and shares (one stream for a batch);
  // it must outlive the simulator.
  Simulator(const Garment& garment, const Body& body, const SimParams& params, Backend& shared)
      : Simulator(garment, body, params, &shared) {}

 private:
  // Tables that no frame writes, with the host vectors they were uploaded
  // from. The pairs of a batch whose tables are the same share one copy
  // (BatchSimulator): every pair then reads the same bytes, which a GPU
  // keeps in its L2 cache once instead of once a pair, and the memory is
  // taken once.
  template <class T>
  struct Table {
    std::vector<T> host;
    Buffer<T> device;
    const T* data() const { return device.data(); }
    bool same_as(const Table& o) const { return sim_detail::same_bytes(host, o.host); }
    void upload() { device.upload(host); }
    void release_host() { std::vector<T>().swap(host); }
  };
  // Whether every table of a equals b's. Tables: a struct of Table members
  // with all(t) tying t's.
  template <class Tables>
  static bool same_tables(const Tables& a, const Tables& b) {
    return std::apply([&](const auto&... x) {
      return std::apply([&](const auto&... y) { return (x.same_as(y) && ...); }, Tables::all(b));
    }, Tables::all(a));
  }
  // The garment's: the constraints, the masses, the attachments, the
  // tethers, the Jacobi tables, the materials' stiffness.
  struct ClothTables {
    Table<PackedConstraint> constraints, jacobi_constraints;  // in colour order; in the Jacobi pass's order
    Table<ColourWeights> colour_weights;                      // Gauss-Seidel's, beside constraints
    Table<DistanceConstraint> general, jacobi_general;        // those that are not pairs (PackedConstraint)
    Table<int> colour_offsets, vertex_constraint_offsets;
    Table<VertexConstraint> vertex_constraints;
    Table<float> inv_mass, type_stiffness, type_compliance;
    Table<Attachment> attach;
    Table<Tether> tethers;
    template <class Self>
    static auto all(Self& t) {
      return std::tie(t.constraints, t.jacobi_constraints, t.colour_weights, t.general, t.jacobi_general, t.colour_offsets,
                      t.vertex_constraint_offsets, t.vertex_constraints, t.inv_mass, t.type_stiffness,
                      t.type_compliance, t.attach, t.tethers);
    }
  };
  // The body's: its triangles, their neighbours across each edge, each
  // vertex's triangles (the normals' gather), the skin.
  struct BodyTables {
    Table<Tri> tris;
    Table<int> edge_neighbor, vertex_offsets, vertex_corners;
    Table<Vec3> skin_bind;
    Table<SkinInfluence> skin_influences;
    template <class Self>
    static auto all(Self& t) {
      return std::tie(t.tris, t.edge_neighbor, t.vertex_offsets, t.vertex_corners, t.skin_bind, t.skin_influences);
    }
  };
  // Frees the host copies, which only the comparisons read.
  template <class Tables>
  static void release_host(Tables& t) {
    std::apply([](auto&... x) { (x.release_host(), ...); }, Tables::all(t));
  }
  // What a garment makes whatever the body it is worn on: its report,
  // topology and tables (build_garment). In a batch, kept for the later
  // pairs given an equal garment (`input`).
  struct BuiltGarment {
    Garment input;
    MeshReport report;
    bool has_tethers = false;
    std::shared_ptr<const ClothTopology> topology;
    std::shared_ptr<ClothTables> unshared;      // built on the host, not yet shared or uploaded
    std::shared_ptr<const ClothTables> tables;  // once a pair has shared (or uploaded) them
  };
  struct BuiltBody {
    Body input;
    MeshReport report;
    std::shared_ptr<const BodyTables> tables;
  };
  // A batch's tables and inputs so far; release_host() once every pair is made.
  struct KnownTables {
    std::vector<std::shared_ptr<ClothTables>> cloth;
    std::vector<std::shared_ptr<BodyTables>> body;
    std::vector<BuiltGarment> garments;
    std::vector<BuiltBody> bodies;
    template <class Built, class Input>
    static Built* find(std::vector<Built>& built, const Input& input) {
      for (Built& b : built)
        if (sim_detail::same_input(b.input, input)) return &b;
      return nullptr;
    }
    void release_host() {
      for (auto& t : cloth) Simulator::release_host(*t);
      for (auto& t : body) Simulator::release_host(*t);
      garments.clear();
      bodies.clear();
    }
  };
  // An equal one of `known` (null: none), else `mine` uploaded and added
  // (without `known`, nothing compares it: its host copies go at once).
  template <class Tables>
  static std::shared_ptr<const Tables> share(std::shared_ptr<Tables> mine,
                                             std::vector<std::shared_ptr<Tables>>* known) {
    if (known)
      for (const auto& t : *known)
        if (same_tables(*t, *mine)) return t;
    std::apply([](auto&... t) { (t.upload(), ...); }, Tables::all(*mine));
    if (known)
      known->push_back(mine);
    else
      release_host(*mine);
    return mine;
  }

  // The checks of a garment that need no body, and what it builds: its
  // report, topology and tables (not uploaded). Host work only, so a batch
  // runs it for its distinct garments at once (BatchSimulator).
  static BuiltGarment build_garment(const Garment& garment, const SimParams& params) {
    BuiltGarment b;
    const std::vector<Vec3> start = to_vec3(garment.positions);
    const std::vector<Tri> tris = to_tris(garment.triangles);
    b.report = validate_mesh(start, tris, "garment");
    std::vector<Vec3> rest = start;
    if (garment.rest_positions.rows() > 0) {
      if (garment.rest_positions.rows() != garment.positions.rows())
        throw InputError("garment: the rest shape has " + std::to_string(garment.rest_positions.rows()) +
                         " vertices, the start shape " + std::to_string(garment.positions.rows()));
      rest = to_vec3(garment.rest_positions);
      validate_mesh(rest, tris, "garment rest shape");
    }
    const int n = static_cast<int>(start.size());
    // Fixed vertices: pins keep their start position, attachments follow the
    // body (whose triangles the simulator checks the attachments against).
    std::vector<char> fixed(n, 0);
    std::vector<Attachment> attach(n, Attachment{-1, -1, 0.f, 0.f, 0.f, 0.f});
    for (int v : garment.pinned) {
      if (v < 0 || v >= n) throw InputError("garment: pinned vertex " + std::to_string(v) + " out of range");
      fixed[v] = 1;
    }
    for (const Attachment& a : garment.attachments) {
      if (a.vertex < 0 || a.vertex >= n)
        throw InputError("garment: attached vertex " + std::to_string(a.vertex) + " out of range");
      fixed[a.vertex] = 1;
      attach[a.vertex] = a;
    }
    b.has_tethers = params.long_range_attachments && std::find(fixed.begin(), fixed.end(), 1) != fixed.end();
    auto topology = std::make_shared<ClothTopology>(
        build_cloth_topology(rest, tris, garment.stitches, params.material.density, fixed));
    auto tables = std::make_shared<ClothTables>();
    if (b.has_tethers) tables->tethers.host = build_tethers(rest, tris, garment.stitches, fixed);
    if (params.solver == Solver::jacobi) {
      // The first pass runs the constraints in jacobi_pass_order; the
      // gather sums them in the order of the topology's.
      JacobiTables jt = build_jacobi_tables(topology->constraints, n, jacobi_pass_order(topology->constraints));
      tables->jacobi_constraints.host = std::move(jt.pass.packed);
      tables->jacobi_general.host = std::move(jt.pass.general);
      tables->vertex_constraint_offsets.host = std::move(jt.vertices.offsets);
      tables->vertex_constraints.host = std::move(jt.vertices.constraints);
    }
    tables->attach.host = std::move(attach);
    tables->inv_mass.host = topology->inv_mass;
    PackedConstraints packed = pack_constraints(topology->constraints);
    tables->constraints.host = std::move(packed.packed);
    tables->general.host = std::move(packed.general);
    const Material& m = params.material;
    // Indexed by ConstraintType.
    std::vector<float> stiffness(kConstraintTypes), compliance(kConstraintTypes);
    stiffness[kStretch] = m.stretch_stiffness;
    stiffness[kShear] = m.shear_stiffness;
    stiffness[kBend] = m.bend_stiffness;
    stiffness[kSeam] = m.seam_stiffness;
    compliance[kStretch] = m.stretch_compliance;
    compliance[kShear] = m.shear_compliance;
    compliance[kBend] = m.bend_compliance;
    compliance[kSeam] = m.seam_compliance;
    if (params.solver == Solver::gauss_seidel)
      tables->colour_weights.host = colour_weights(tables->constraints.host, topology->inv_mass, stiffness, compliance);
    tables->type_stiffness.host = std::move(stiffness);
    tables->type_compliance.host = std::move(compliance);
    tables->colour_offsets.host = topology->colour_offsets;
    b.topology = std::move(topology);
    b.unshared = std::move(tables);
    return b;
  }
  // The body's tables: its topology and its skin.
  std::shared_ptr<BodyTables> build_body_tables(const Body& body) const {
    auto tables = std::make_shared<BodyTables>();
    BodyTopology bt = build_body_topology(num_body_vertices_, to_tris(body.triangles));
    tables->tris.host = std::move(bt.tris);
    tables->edge_neighbor.host = std::move(bt.edge_neighbor);
    tables->vertex_offsets.host = std::move(bt.vertex_offsets);
    tables->vertex_corners.host = std::move(bt.vertex_corners);
    tables->skin_bind.host = body.skin.bind_vertices;
    tables->skin_influences.host = body.skin.influences;
    return tables;
  }

  // known: a batch's tables so far (BatchSimulator), or null. The
  // simulator takes those that equal its own, else adds its own.
  Simulator(const Garment& garment, const Body& body, const SimParams& params, Backend* shared,
            KnownTables* known = nullptr)
      : params_(params),
        owned_backend_(shared ? nullptr : new Backend()),
        backend_(shared ? shared : owned_backend_.get()),
        dbvh_(*backend_),
        sbvh_(*backend_) {
    params_.validate();
    if (!Backend::has_fused_path && params_.frame_path == FramePath::fused)
      throw InputError(std::string("SimParams::frame_path = fused needs a GPU backend; the ") + Backend::name +
                       " backend runs a launch per stage (use automatic)");
    const std::vector<Vec3> start = to_vec3(garment.positions);
    const std::vector<Tri> tris = to_tris(garment.triangles);
    // A garment (body) equal to one an earlier pair of the batch was given,
    // or that the batch built ahead, makes the same reports, topology and
    // tables: they are taken, not built again.
    BuiltGarment* built = known ? known->find(known->garments, garment) : nullptr;
    BuiltGarment mine;
    if (!built) {
      mine = build_garment(garment, params_);
      built = &mine;
    }
    const BuiltBody* same_body = known ? known->find(known->bodies, body) : nullptr;
    garment_report_ = built->report;
    body_vertices_host_ = to_vec3(body.rest_vertices);
    num_vertices_ = static_cast<int>(start.size());
    num_body_vertices_ = static_cast<int>(body_vertices_host_.size());
    num_body_tris_ = static_cast<int>(body.triangles.rows());
    if (same_body) {
      body_report_ = same_body->report;
    } else {
      // An empty body (no vertices, no triangles) is allowed: the cloth then only falls.
      if (num_body_vertices_ > 0 || num_body_tris_ > 0)
        body_report_ = validate_mesh(body_vertices_host_, to_tris(body.triangles), "body");
      if (!body.skin.empty()) {
        validate_skin(body.skin, "body");
        if (static_cast<int>(body.skin.bind_vertices.size()) != num_body_vertices_)
          throw InputError("body: the skin has " + std::to_string(body.skin.bind_vertices.size()) +
                           " bind vertices, the body " + std::to_string(num_body_vertices_));
      }
    }
    num_joints_ = body.skin.empty() ? 0 : body.skin.num_joints;
    if (num_joints_ > 0) joints_.resize(num_joints_);
    for (const Attachment& a : garment.attachments)
      if (a.triangle < 0 || a.triangle >= num_body_tris_)
        throw InputError("garment: attachment of vertex " + std::to_string(a.vertex) + " names body triangle " +
                         std::to_string(a.triangle) + " out of range");
    has_tethers_ = built->has_tethers;
    topology_ = built->topology;
    if (!built->tables) built->tables = share(std::move(built->unshared), known ? &known->cloth : nullptr);
    tables_ = built->tables;
    if (known && built == &mine) {
      mine.input = garment;
      known->garments.push_back(std::move(mine));
    }
    if (same_body) {
      body_tables_ = same_body->tables;
    } else {
      body_tables_ = share(build_body_tables(body), known ? &known->body : nullptr);
      if (known) known->bodies.push_back({body, body_report_, body_tables_});
    }
    x_.upload(start);
    x_prev_.upload(start);
    fixed_target_.upload(start);  // pins stay where they start
    if (params_.face_collisions) {
      const FaceSamples fs = build_face_samples(tris, num_vertices_);
      face_samples_.upload(fs.samples);
      face_offsets_.upload(fs.offsets);
      vertex_face_samples_.upload(fs.vertex_samples);
      face_push_.resize(fs.samples.size());
    }
    if (params_.solver == Solver::jacobi) {
      jacobi_steps_.resize(topology_->constraints.size());
      jacobi_predicted_.resize(num_vertices_);
    }
    body_prev_.upload(body_vertices_host_);
    body_cur_.upload(body_vertices_host_);
    face_normals_.resize(num_body_tris_);
    vertex_normals_.resize(num_body_vertices_);
    body_triangles_.resize(num_body_tris_);
    tri_boxes_.resize(num_body_tris_);
    swept_boxes_.resize(num_body_tris_);
    hit_.resize(num_vertices_);
    contact_.resize(num_vertices_);
    candidate_.resize(num_vertices_);
    // A query that does not wait keeps its record and answers here; the
    // fused path keeps every query so (ClothFrame::substeps_in_one_sequence).
    const QuerySchedule asked = params_.query_schedule_asked();
    if (asked.refresh_lead > 0 || asked.first_query_lag > 0 || Backend::has_fused_path) {
      refresh_queries_.resize(num_vertices_);
      refreshed_.resize(num_vertices_);
    }
    flags_.resize(num_vertices_);
    counter_.set(*backend_, {GarmentMarks{hit_.data(), contact_.data()}}, {num_vertices_});
    scratch_.resize(std::max<std::size_t>(num_vertices_, topology_->constraints.size()));

    backend_->fill(candidate_.data(), candidate_.size(), -1);
    backend_->fill(hit_.data(), hit_.size(), -1);  // no feature points before the first frame
    // Both trees exist from here on (the D-BVH over the rest pose, not yet
    // swept), so every buffer that a frame reads has its final address.
    body_pose_frame().swept_boxes(*backend_);
    if (params_.feature_points) dbvh_.build(swept_boxes_.data(), num_body_tris_, false);
    update_body_pose(true);
    check_query_schedule();
    check_initial_penetration();
    if (cloth_frame().first_query_lag_taken() > 1) {
      // The first frame's first collisions use these (where the garment
      // starts), as a later frame's use the last frame's. (With a lag of 1
      // the first collision takes the query's answers: none comes before.)
      LaunchExec<Backend> ex{*backend_, topology_->colour_offsets};
      ex.for_each(num_vertices_, cloth_frame().candidates);
    }
    choose_frame_path();
    backend_->synchronize();
  }

 public:
  // Advances one body frame; `body_k` are the body's vertices at pose k.
  void step(const MatrixX3f& body_k) {
    load_pose(body_k, "step");
    step_loaded_pose();
  }

  // Advances one body frame of a skinned body (Body::skin): the pose is
  // skinned on the backend from one transform a joint.
  void step_skinned(const std::vector<JointTransform>& joints) {
    if (num_joints_ == 0) throw InputError("step_skinned: the body was given without a skin");
    validate_joint_transforms(joints, num_joints_, "step_skinned");
    backend_->upload_async(joints_.data(), joints.data(), joints.size());
    backend_->copy(body_prev_.data(), body_cur_.data(), body_cur_.size());
    backend_->for_each(num_body_vertices_,
                       SkinVertices{body_tables_->skin_bind.data(), body_tables_->skin_influences.data(), joints_.data(), body_cur_.data()});
    advance();
  }

  // The body at the current pose, copied to the host.
  MatrixX3f body_positions() const { return to_matrix(body_cur_.to_host()); }

  // The path that runs the cloth stages (never `automatic`).
  FramePath frame_path() const { return fused_ ? FramePath::fused : FramePath::multi_kernel; }
  // The blocks of the thread-block cluster that runs the fused path (0 on
  // the multi-kernel path).
  int cluster_blocks() const { return fused_ ? cluster_blocks_ : 0; }

 private:
  friend class BatchSimulator<Backend, Integrator, BVH>;

  // Checks a pose and keeps it in `out` (default: body_vertices_host_).
  void load_pose(const MatrixX3f& body_k, const char* where, Vec3* out = nullptr) {
    if (body_k.rows() != num_body_vertices_)
      throw InputError(std::string(where) + ": the body has " + std::to_string(body_k.rows()) +
                       " vertices, expected " + std::to_string(num_body_vertices_) + " (its topology is fixed)");
    if (!out) out = body_vertices_host_.data();
    for (Eigen::Index i = 0; i < body_k.rows(); ++i) {
      out[i] = {body_k(i, 0), body_k(i, 1), body_k(i, 2)};
      if (!is_finite(out[i])) throw InputError(std::string(where) + ": body vertex " + std::to_string(i) + " is NaN or Inf");
    }
  }

  // The frame on the pose that load_pose kept.
  void step_loaded_pose() {
    // Copy rather than swap: the buffers keep their addresses, which the
    // captured frame graphs of a GPU backend refer to.
    backend_->copy(body_prev_.data(), body_cur_.data(), body_cur_.size());
    backend_->upload_async(body_cur_.data(), body_vertices_host_.data(), body_vertices_host_.size());
    advance();
  }

  // Which trees the frame about to run rebuilds (the others are refitted).
  struct Rebuilds {
    bool dbvh, sbvh;
  };
  Rebuilds rebuilds_for(int frame) const {
    return {params_.feature_points && (frame - 1) % params_.dbvh_rebuild_interval == 0,
            frame % params_.sbvh_rebuild_interval == 0};
  }

  // The frame, once the body's pose k is in body_cur_ and pose k-1 in
  // body_prev_: one graph launch on a GPU backend, a graph for each kind of
  // frame (which trees it rebuilds).
  void advance() {
    ++frame_;
    const Rebuilds r = rebuilds_for(frame_);
    backend_->replay(frame_graphs_[(r.dbvh ? 1 : 0) + (r.sbvh ? 2 : 0)], [&] {
      backend_->record(events_[kFrameStart]);
      // Two branches, at once on a GPU backend (each of a small garment's
      // stages fills a fraction of the device): the D-BVH and the feature
      // points read no normal, triangle record or S-BVH; the body's pose and
      // the S-BVH read no cloth state.
      backend_->fork_join(
          [&] {
            body_pose_frame().swept_boxes(*backend_);
            if (params_.feature_points) update_tree(dbvh_, r.dbvh, swept_boxes_.data());
            backend_->record(events_[kDbvhDone]);
            if (!fused_) {  // else the fused kernel drives the cloth itself
              LaunchExec<Backend> ex{*backend_, topology_->colour_offsets};
              cloth_frame().drive(ex);
            }
            backend_->record(events_[kDriveDone]);
          },
          [&] {
            backend_->record(events_[kSbvhStart]);
            update_body_pose(r.sbvh);
            backend_->record(events_[kSbvhDone]);
          });
      backend_->record(events_[kTreesDone]);
      run_cloth();
      backend_->record(events_[kFrameEnd]);
    });
    stats_valid_ = false;
    stage_times_ = true;
  }

  void update_tree(BvhType& tree, bool rebuild, const Aabb* boxes) {
    if (rebuild)
      tree.build(boxes, num_body_tris_, false);
    else
      tree.refit(boxes, num_body_tris_, false);
  }

  // The cloth's iterations once both trees are up to date: fused (with the
  // feature points), or a launch per stage.
  void run_cloth() {
    if constexpr (Backend::has_fused_path) {
      if (fused_) {
        backend_->run_cluster(fused_program_.data(), kFusedCloth, cluster_blocks_, params_.solver == Solver::jacobi);
        return;
      }
    }
    LaunchExec<Backend> ex{*backend_, topology_->colour_offsets};
    cloth_frame().solve(ex);
  }

 public:
  // Per-stage times and counts of the last frame (synchronizes with the
  // backend). The first call after a frame makes the counts: one reduction
  // over the vertices (a batch counts all its pairs in one:
  // BatchSimulator::counts). On the fused path the feature points are
  // timed with the iterations; in a fused batch, stage times are 0 (see
  // BatchSimulator::last_frame_ms).
  const FrameStats& stats() {
    if (!stats_valid_ && frame_ > 0) {
      FrameStats s;
      s.frame = frame_;
      if (stage_times_) {
        s.dbvh_ms = backend_->elapsed_ms(events_[kFrameStart], events_[kDbvhDone]);
        s.feature_points_ms = backend_->elapsed_ms(events_[kDbvhDone], events_[kDriveDone]);
        s.sbvh_ms = backend_->elapsed_ms(events_[kSbvhStart], events_[kSbvhDone]);
        s.iterations_ms = backend_->elapsed_ms(events_[kTreesDone], events_[kFrameEnd]);
        s.total_ms = backend_->elapsed_ms(events_[kFrameStart], events_[kFrameEnd]);
      }
      // Counted here, not in the frame, which a caller who never asks then
      // does not pay for: hit_ and contact_ hold the last frame's.
      const FrameCounts c = counter_.count().front();
      s.feature_points = c.feature_points;
      s.contacts = c.contacts;
      const BvhStatus sb = sbvh_.status();
      s.sbvh_depth = sb.depth;
      s.bvh_non_finite = sb.non_finite_boxes;
      if (params_.feature_points) {
        const BvhStatus db = dbvh_.status();
        s.dbvh_depth = db.depth;
        s.bvh_non_finite += db.non_finite_boxes;
      }
      stats_ = s;
      stats_valid_ = true;
    }
    return stats_;
  }

  // Cloth positions, copied to the host.
  MatrixX3f positions() const { return to_matrix(x_.to_host()); }
  // The positions in backend memory (device memory on a GPU backend): N
  // packed xyz floats, valid until the next step().
  const float* positions_view() const { return reinterpret_cast<const float*>(x_.data()); }
  int num_vertices() const { return num_vertices_; }
  int frame() const { return frame_; }
  const ClothTopology& topology() const { return *topology_; }
  // What the input checks allowed but found (zero-area triangles, non-manifold edges).
  const MeshReport& garment_report() const { return garment_report_; }
  const MeshReport& body_report() const { return body_report_; }
  const SimParams& params() const { return params_; }
  Backend& backend() { return *backend_; }

  // Per-vertex driving triangle of the last frame's feature points (-1: none),
  // and per-vertex contact triangle after the last iteration.
  std::vector<int> feature_point_triangles() const { return hit_.to_host(); }
  std::vector<int> contact_triangles() const { return contact_.to_host(); }

  // Signed distance of each cloth vertex to the body at the current pose.
  std::vector<float> signed_distances() {
    backend_->for_each(num_vertices_, SignedDistances<View>{x_.data(), body_view(), sbvh_.view(), scratch_.data()});
    std::vector<float> d = scratch_.to_host();
    d.resize(num_vertices_);
    return d;
  }

  QualityMetrics measure() {
    QualityMetrics q;
    q.vertices = num_vertices_;
    const std::vector<float> d = signed_distances();
    double depth_sum = 0;
    for (float v : d) {
      if (!std::isfinite(v)) {
        q.finite = false;
        continue;
      }
      if (v < 0.f) {
        ++q.inside;
        depth_sum += -v;
        q.max_depth = std::max(q.max_depth, static_cast<double>(-v));
      }
    }
    q.mean_depth = q.inside ? depth_sum / q.inside : 0.0;
    const std::size_t nc = topology_->constraints.size();
    backend_->for_each(nc, ConstraintStrain{x_.data(), tables_->constraints.data(), scratch_.data()});
    std::vector<float> strain = scratch_.to_host();
    double sum = 0;
    std::vector<float> edges;  // the strained constraints (stretch and shear)
    edges.reserve(nc);
    for (std::size_t c = 0; c < nc; ++c)
      if (strain[c] >= 0.f) {
        if (!std::isfinite(strain[c])) q.finite = false;
        q.max_strain = std::max(q.max_strain, static_cast<double>(strain[c]));
        sum += strain[c];
        edges.push_back(strain[c]);
      }
    q.mean_strain = edges.empty() ? 0.0 : sum / edges.size();
    auto percentile = [&](double f) {
      const std::size_t k = static_cast<std::size_t>(f * static_cast<double>(edges.size() - 1));
      std::nth_element(edges.begin(), edges.begin() + k, edges.end());
      return static_cast<double>(edges[k]);
    };
    if (!edges.empty()) {
      q.strain_p50 = percentile(0.5);
      q.strain_p99 = percentile(0.99);
    }
    backend_->for_each(nc, ConstraintGap{x_.data(), tables_->constraints.data(), tables_->general.data(), scratch_.data()});
    const std::vector<float> gap = scratch_.to_host();
    for (std::size_t c = 0; c < nc; ++c)
      if (topology_->constraints[c].type == kSeam) q.max_seam_gap = std::max(q.max_seam_gap, static_cast<double>(gap[c]));
    const std::vector<Vec3> x = x_.to_host(), xp = x_prev_.to_host();
    const double h = params_.frame_dt / params_.iterations;
    for (int i = 0; i < num_vertices_; ++i) {
      if (!is_finite(x[i])) q.finite = false;
      if (topology_->inv_mass[i] > 0.f) {
        const double v2 = length_squared(x[i] - xp[i]) / (h * h);
        q.kinetic_energy += 0.5 * v2 / topology_->inv_mass[i];
        q.max_speed = std::max(q.max_speed, std::sqrt(v2));
      }
    }
    return q;
  }

 private:
  BodyView body_view() const {
    return BodyView{body_triangles_.data(), num_body_tris_};
  }

  // Normals, triangle boxes and the S-BVH of the body at the current pose.
  void update_body_pose(bool rebuild) {
    body_pose_frame().pose(*backend_);
    update_tree(sbvh_, rebuild, tri_boxes_.data());
  }

  BodyPoseFrame body_pose_frame() {
    return BodyPoseFrame{
        SweptBoxes{body_prev_.data(), body_cur_.data(), body_tables_->tris.data(), params_.thickness, swept_boxes_.data()},
        FaceNormals{body_cur_.data(), body_tables_->tris.data(), face_normals_.data()},
        VertexNormals{body_cur_.data(), body_tables_->tris.data(), face_normals_.data(), body_tables_->vertex_offsets.data(),
                      body_tables_->vertex_corners.data(), vertex_normals_.data()},
        BodyTriangles{body_cur_.data(), body_tables_->tris.data(), face_normals_.data(), vertex_normals_.data(),
                      body_tables_->edge_neighbor.data(), body_triangles_.data(), tri_boxes_.data()},
        num_body_tris_,
        num_body_vertices_,
        params_.feature_points};
  }

  // Walk: the collision's walk (WalkKeepsCorners; the fused paths' program
  // takes WalkReloadsCorners).
  template <class Walk = WalkKeepsCorners>
  ClothFrame<Integrator, View, Walk> cloth_frame() {
    const float h = params_.frame_dt / static_cast<float>(params_.iterations);
    const float keep = fmaxf(0.f, 1.f - params_.material.damping * h);
    const int n = params_.iterations, refreshes = std::min(params_.contact_refreshes, n - 1);
    const Integrate<Integrator> integrate{x_.data(), x_prev_.data(), tables_->inv_mass.data(), fixed_target_.data(),
                                          params_.gravity, h, keep};
    const Collide<View> collide{tables_->inv_mass.data(), tables_->attach.data(), body_view(), candidate_.data(),
                                params_.thickness,        params_.friction_static, params_.friction_kinetic,
                                contact_.data(),          sbvh_.view()};
    const TetherCollide<Integrator, View, Walk> finish{integrate, has_tethers_ ? tables_->tethers.data() : nullptr,
                                                       collide};
    const bool jacobi = params_.solver == Solver::jacobi;
    const float relaxation = params_.relaxation_in_effect();
    return ClothFrame<Integrator, View, Walk>{
        FeaturePoints<View>{x_.data(), x_prev_.data(), tables_->inv_mass.data(), body_prev_.data(), body_cur_.data(),
                            body_tables_->tris.data(), dbvh_.view(), params_.thickness, hit_.data()},
        PlaceAttachments{tables_->attach.data(), body_cur_.data(), body_tables_->tris.data(), face_normals_.data(),
                         fixed_target_.data()},
        ContactCandidates<View>{x_.data(), x_prev_.data(), tables_->inv_mass.data(), tables_->attach.data(), fixed_target_.data(),
                                body_view(), sbvh_.view(), params_.collision_radius, static_cast<float>(n),
                                candidate_.data(), hit_.data()},
        integrate,
        ProjectColour<Integrator>{x_.data(), tables_->inv_mass.data(), tables_->constraints.data(),
                                  tables_->colour_weights.data(), tables_->general.data(), h, relaxation},
        finish,
        JacobiSubstep<Integrator, View, Walk>{integrate, tables_->jacobi_constraints.data(),
                                              tables_->jacobi_general.data(), tables_->type_stiffness.data(),
                                              tables_->type_compliance.data(), jacobi_predicted_.data(),
                                              jacobi_steps_.data(), tables_->vertex_constraint_offsets.data(),
                                              tables_->vertex_constraints.data(), relaxation, finish},
        tables_->colour_offsets.data(),
        static_cast<int>(topology_->colour_offsets.size()) - 1,
        num_vertices_,
        static_cast<int>(topology_->constraints.size()),
        n,
        refreshes,
        refreshes > 0 ? (n - 1 + refreshes - 1) / refreshes : 1,
        params_.feature_points,
        jacobi,
        FaceCollide<View>{x_.data(), jacobi ? jacobi_predicted_.data() : nullptr, tables_->inv_mass.data(),
                          face_samples_.data(), candidate_.data(), body_view(), sbvh_.view(), params_.thickness,
                          face_push_.data()},
        FaceGather{x_.data(), jacobi ? nullptr : x_prev_.data(), jacobi ? jacobi_predicted_.data() : nullptr,
                   tables_->inv_mass.data(), face_offsets_.data(), vertex_face_samples_.data(), face_push_.data()},
        params_.face_collisions ? static_cast<int>(face_samples_.size()) : 0,
        params_.query_schedule_asked().refresh_lead,
        refresh_queries_.data(),
        refreshed_.data(),
        params_.query_schedule_asked().first_query_lag};
  }

  // The whole frame as one program for the fused path; `input` and
  // `joints`: where a batch puts this body's next pose, or its joints.
  FusedProgram fused_program(const Vec3* input, const JointTransform* joints) {
    return FusedProgram{NextPose{input, body_prev_.data(), body_cur_.data()},
                        SkinNextPose{SkinVertices{body_tables_->skin_bind.data(), body_tables_->skin_influences.data(), joints, body_cur_.data()},
                                     body_prev_.data()},
                        body_pose_frame(),
                        dbvh_.refit_program(swept_boxes_.data()), sbvh_.refit_program(tri_boxes_.data()),
                        cloth_frame<WalkReloadsCorners>()};
  }

  // The cluster path where the backend has it and the parameters ask for
  // it. `automatic` runs a launch per stage: on an H100 that was faster than
  // the cluster at every size measured (docs/gpu-fast-path.md).
  void choose_frame_path() {
    if constexpr (Backend::has_fused_path) {
      fused_ = params_.frame_path == FramePath::fused && num_vertices_ > 0;
      if (fused_) {
        const FusedProgram program = fused_program(nullptr, nullptr);
        fused_program_.upload(&program, 1);
        cluster_blocks_ = backend_->template prepare_cluster<FusedProgram>(params_.solver == Solver::jacobi);
      }
    }
  }

  // A lead that some refresh of the frame cannot take, or a lag that the
  // first refresh leaves no room for, is an error, not shortened in silence;
  // the solver's (-1) are shortened (ClothFrame::lead_of,
  // first_query_lag_taken).
  void check_query_schedule() {
    const std::string schedule = std::to_string(params_.iterations) + " iterations and " +
                                 std::to_string(params_.contact_refreshes) + " contact refreshes";
    const int largest = cloth_frame().largest_lead();
    const int lead = params_.query_schedule_asked().refresh_lead;
    if (params_.refresh_lead > largest)
      throw InputError("SimParams::refresh_lead " + std::to_string(params_.refresh_lead) + ": with " + schedule +
                       ", a refresh can start at most " + std::to_string(largest) + " iterations early");
    const int largest_lag = cloth_frame().largest_first_query_lag();
    if (params_.first_query_lag > largest_lag)
      throw InputError("SimParams::first_query_lag " + std::to_string(params_.first_query_lag) + ": with " + schedule +
                       " and a refresh_lead of " + std::to_string(lead) + ", at most " +
                       std::to_string(largest_lag) + " iterations can run before the first refresh starts");
  }

  void check_initial_penetration() {
    if (params_.resolve_initial_penetration) {
      backend_->for_each(num_vertices_, sim_detail::ResolveInside<View>{
                                           x_.data(), x_prev_.data(), body_view(), sbvh_.view(), params_.thickness,
                                           flags_.data()});
      return;
    }
    const std::vector<float> d = signed_distances();
    int inside = 0, first = -1;
    for (int i = 0; i < num_vertices_; ++i)
      if (d[i] < 0.f && topology_->inv_mass[i] > 0.f) {
        if (first < 0) first = i;
        ++inside;
      }
    if (inside > 0)
      throw InputError("garment: " + std::to_string(inside) + " vertices start inside the body (first: vertex " +
                       std::to_string(first) + ", depth " + std::to_string(-d[first]) +
                       " m); set SimParams::resolve_initial_penetration to push them out");
  }

  SimParams params_;
  std::unique_ptr<Backend> owned_backend_;  // null when the backend is shared
  Backend* backend_;
  BvhType dbvh_, sbvh_;
  int num_vertices_ = 0, num_body_vertices_ = 0, num_body_tris_ = 0;
  int frame_ = 0;
  std::shared_ptr<const ClothTopology> topology_;  // this garment's, or an equal one's in a batch
  MeshReport garment_report_, body_report_;
  std::vector<Vec3> body_vertices_host_;
  Buffer<Vec3> x_, x_prev_, fixed_target_;
  // With face collisions only: build_face_samples, and FaceCollide's pushes.
  Buffer<Tri> face_samples_;
  Buffer<int> face_offsets_, vertex_face_samples_;
  Buffer<Vec3> face_push_;
  // Jacobi only: the constraints in the first pass's order, each vertex's
  // prediction, each constraint's step, and the constraints of each vertex
  // (VertexConstraints).
  Buffer<JacobiPrediction> jacobi_predicted_;
  Buffer<JacobiStep> jacobi_steps_;
  std::shared_ptr<const ClothTables> tables_;  // this garment's, or an equal one's in a batch
  Buffer<float> scratch_;
  bool has_tethers_ = false;
  int num_joints_ = 0;
  Buffer<JointTransform> joints_;
  std::shared_ptr<const BodyTables> body_tables_;  // this body's, or an equal one's in a batch
  Buffer<Vec3> body_prev_, body_cur_, face_normals_, vertex_normals_;
  Buffer<BodyTriangle> body_triangles_;
  Buffer<Aabb> tri_boxes_, swept_boxes_;
  Buffer<int> hit_, candidate_, contact_, flags_;
  sim_detail::MarkCounter<Backend> counter_;  // stats()' counts
  Buffer<RefreshQuery> refresh_queries_;  // a refresh started early (SimParams::refresh_lead)
  Buffer<int> refreshed_;
  // Where a frame's stage times are taken (stats()).
  enum FramePoint { kFrameStart, kDbvhDone, kDriveDone, kSbvhStart, kSbvhDone, kTreesDone, kFrameEnd, kFramePoints };
  typename Backend::Event events_[kFramePoints];
  typename Backend::Graph frame_graphs_[4];  // by the trees a frame rebuilds: D-BVH 1, S-BVH 2
  bool fused_ = false;
  Buffer<FusedProgram> fused_program_;
  int cluster_blocks_ = 0;
  FrameStats stats_;
  bool stats_valid_ = false;
  bool stage_times_ = false;  // events_ hold the last frame's stages
};

}  // namespace tryon
