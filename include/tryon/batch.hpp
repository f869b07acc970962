// BatchSimulator: many independent (garment, body) pairs stepped together,
// with one set of parameters. Each pair is a Simulator of its own (same
// results as a single run), on one shared backend.
//
// On a GPU backend with the fused path, a frame of the whole batch is one
// copy of every body pose and one kernel launch, one thread block per pair
// (tryon/cloth/frame.hpp, FusedFrame); frames that rebuild a tree run the
// part before the rebuild as one launch, every pair's rebuild at once
// (Lbvh::BatchBuild: a few launches, not a dozen a pair), then the cloth as
// one launch; each kind of frame is captured into a CUDA graph.
// Elsewhere (the CPU backend, SimParams::frame_path = multi_kernel, or a
// garment too large for a block) each pair runs its own frame in turn.
#pragma once

#include <algorithm>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "tryon/simulator.hpp"

namespace tryon {

template <class Backend, class Integrator = Verlet, template <class> class BVH = Lbvh>
class BatchSimulator {
 public:
  using Instance = Simulator<Backend, Integrator, BVH>;
  using FusedProgram = typename Instance::FusedProgram;

  // garments[i] is worn on bodies[i].
  BatchSimulator(const std::vector<Garment>& garments, const std::vector<Body>& bodies, const SimParams& params) {
    if (garments.size() != bodies.size())
      throw InputError("BatchSimulator: " + std::to_string(garments.size()) + " garments for " +
                       std::to_string(bodies.size()) + " bodies (one body a garment)");
    if (garments.empty()) throw InputError("BatchSimulator: an empty batch");
    build_distinct_garments(garments, params);
    instances_.reserve(garments.size());
    for (std::size_t i = 0; i < garments.size(); ++i) {
      try {
        instances_.emplace_back(new Instance(garments[i], bodies[i], params, &backend_, &tables_));
      } catch (const InputError& e) {
        throw InputError("BatchSimulator: pair " + std::to_string(i) + ": " + e.what());
      }
    }
    tables_.release_host();  // no pair compares them any more
    input_offsets_.push_back(0);
    joint_offsets_.push_back(0);
    for (const auto& s : instances_) {
      input_offsets_.push_back(input_offsets_.back() + s->num_body_vertices_);
      joint_offsets_.push_back(joint_offsets_.back() + s->num_joints_);
    }
    packed_host_.resize(input_offsets_.back());
    packed_.resize(input_offsets_.back());
    packed_joints_host_.resize(joint_offsets_.back());
    packed_joints_.resize(joint_offsets_.back());
    choose_path(params.frame_path);
  }

  int size() const { return static_cast<int>(instances_.size()); }
  // The copies of garment tables (constraints, masses, attachments, tethers;
  // Simulator::ClothTables) and of body tables (triangles, their
  // neighbours, the skin; Simulator::BodyTables) the batch holds: pairs
  // whose garments (bodies) give the same tables share one copy, so a batch
  // of one garment on one body model holds 1 of each.
  int garment_tables() const { return static_cast<int>(tables_.cloth.size()); }
  int body_tables() const { return static_cast<int>(tables_.body.size()); }
  Instance& operator[](int i) { return *instances_.at(static_cast<std::size_t>(i)); }
  const Instance& operator[](int i) const { return *instances_.at(static_cast<std::size_t>(i)); }
  // Whether the batch runs as one launch a stage (else pair by pair).
  bool fused() const { return fused_; }

  // Tuning of the fused kernel: blocks a multiprocessor holds, 1 (a block
  // of 1,024 threads a pair) or 2 (two blocks of 512 threads; needs two
  // blocks' shared memory on one multiprocessor, else 1 is used); 0, the
  // default: 1, measured the faster for both solvers
  // (docs/gpu-fast-path-runs.md). Returns the setting in effect.
  int set_blocks_per_sm(int blocks) {
    if (blocks < 0 || blocks > 2) throw InputError("BatchSimulator::set_blocks_per_sm: 0, 1 or 2, not " + std::to_string(blocks));
    // The frames' graphs hold the kernel they were captured with.
    if (frame() > 0) throw InputError("BatchSimulator::set_blocks_per_sm: call it before the first step");
    if constexpr (Backend::has_fused_path) {
      const bool two_fit = 2 * (shared_bytes_ + 1024) <= backend_.fused_shared_limit();
      blocks_per_sm_ = blocks == 2 && two_fit ? 2 : 1;
    }
    return blocks_per_sm_;
  }
  int frame() const { return instances_.front()->frame(); }
  Backend& backend() { return backend_; }

  // Advances every pair by one frame; bodies_k[i] is body i at pose k.
  void step(const std::vector<MatrixX3f>& bodies_k) {
    if (bodies_k.size() != instances_.size())
      throw InputError("BatchSimulator::step: " + std::to_string(bodies_k.size()) + " poses for " +
                       std::to_string(instances_.size()) + " pairs");
    // Every pose is checked before any frame is queued. Pairs in parallel on
    // the host: the conversion of every pose is the batch's largest host cost.
    run_on_host_for_each_pair([&](std::size_t i) {
      instances_[i]->load_pose(bodies_k[i], "BatchSimulator::step",
                               fused_ ? packed_host_.data() + input_offsets_[i] : nullptr);
    });
    if (!fused_) {
      for (auto& s : instances_) s->step_loaded_pose();
      return;
    }
    backend_.record(frame_events_[0]);
    backend_.upload_async(packed_.data(), packed_host_.data(), packed_host_.size());
    advance_fused(kFusedBodyInput);
  }

  // Advances every pair of skinned bodies (Body::skin) by one frame;
  // joints[i] are body i's joint transforms at pose k. A fused batch
  // uploads them all in one copy and skins every body in its block.
  void step_skinned(const std::vector<std::vector<JointTransform>>& joints) {
    if (joints.size() != instances_.size())
      throw InputError("BatchSimulator::step_skinned: " + std::to_string(joints.size()) + " joint sets for " +
                       std::to_string(instances_.size()) + " pairs");
    run_on_host_for_each_pair([&](std::size_t i) {
      const Instance& s = *instances_[i];
      if (s.num_joints_ == 0) throw InputError("BatchSimulator::step_skinned: pair " + std::to_string(i) +
                                               ": the body was given without a skin");
      validate_joint_transforms(joints[i], s.num_joints_, "BatchSimulator::step_skinned");
      if (fused_) std::copy(joints[i].begin(), joints[i].end(), packed_joints_host_.begin() + joint_offsets_[i]);
    });
    if (!fused_) {
      for (std::size_t i = 0; i < instances_.size(); ++i) instances_[i]->step_skinned(joints[i]);
      return;
    }
    backend_.record(frame_events_[0]);
    backend_.upload_async(packed_joints_.data(), packed_joints_host_.data(), packed_joints_host_.size());
    advance_fused(kFusedBodySkin);
  }

  // Every pair's feature points and contacts of its last frame (pair i's
  // are those of operator[](i).stats()), counted in one reduction over all
  // the pairs' vertices: one launch, not one a pair (synchronizes). Made at
  // each call, so a pair stepped on its own is counted as it is now.
  const std::vector<FrameCounts>& counts() {
    if (!counter_ready_) {  // every pair's marks keep their address from its construction on
      std::vector<GarmentMarks> marks;
      std::vector<int> vertices;
      for (const auto& s : instances_) {
        marks.push_back({s->hit_.data(), s->contact_.data()});
        vertices.push_back(s->num_vertices_);
      }
      counter_.set(backend_, marks, vertices);
      counter_ready_ = true;
    }
    counts_ = counter_.count();
    for (std::size_t i = 0; i < instances_.size(); ++i)
      if (instances_[i]->frame() == 0) counts_[i] = FrameCounts{0, 0};  // as stats(): no frame yet
    return counts_;
  }

  // Device time of the last fused frame of the whole batch, from the input's
  // upload to the end (synchronizes); 0 when the batch runs pair by pair.
  double last_frame_ms() { return timed_ ? backend_.elapsed_ms(frame_events_[0], frame_events_[1]) : 0.0; }

 private:
  // Every pair has the same parameters; the fused kernels are built a solver each.
  bool jacobi() const { return instances_.front()->params_.solver == Solver::jacobi; }

  // One block a pair where the backend has the fused path and every pair's
  // positions fit in a block's shared memory; else pair by pair (or an
  // error, when the parameters ask for the fused path; on a backend without
  // one, each pair's Simulator has refused it already).
  void choose_path(FramePath path) {
    if constexpr (Backend::has_fused_path) {
      // The fused kernel has no face collisions (ClothFrame::run).
      const SimParams& p = instances_.front()->params_;
      if (path == FramePath::multi_kernel || p.face_collisions) return;
      const std::size_t limit = backend_.fused_shared_limit();
      const std::size_t per_vertex = sizeof(Vec3);  // a vertex's position, with either solver
      for (std::size_t i = 0; i < instances_.size(); ++i) {
        const std::size_t bytes = static_cast<std::size_t>(instances_[i]->num_vertices()) * per_vertex;
        if (bytes > limit) {
          if (path == FramePath::fused)
            throw InputError("BatchSimulator: SimParams::frame_path = fused: pair " + std::to_string(i) + "'s " +
                             std::to_string(instances_[i]->num_vertices()) + " vertices need " +
                             std::to_string(bytes) + " bytes of shared memory, the device allows " +
                             std::to_string(limit) + " a block (about " + std::to_string(limit / per_vertex) +
                             " vertices); use automatic or multi_kernel");
          return;
        }
        shared_bytes_ = std::max(shared_bytes_, bytes);
      }
      std::vector<FusedProgram> programs;
      for (std::size_t i = 0; i < instances_.size(); ++i)
        programs.push_back(instances_[i]->fused_program(packed_.data() + input_offsets_[i],
                                                        packed_joints_.data() + joint_offsets_[i]));
      programs_.upload(programs);
      backend_.template prepare_fused<FusedProgram>(shared_bytes_, jacobi());
      prepare_batch_builds();
      fused_ = true;
      set_blocks_per_sm(0);
    }
  }

  // The rebuilds of the fused path: every pair's tree of a kind at once.
  void prepare_batch_builds() {
    std::vector<Tree*> dbvh, sbvh;
    std::vector<const Aabb*> swept, tris;
    std::vector<int> counts;
    for (auto& s : instances_) {
      dbvh.push_back(&s->dbvh_);
      sbvh.push_back(&s->sbvh_);
      swept.push_back(s->swept_boxes_.data());
      tris.push_back(s->tri_boxes_.data());
      counts.push_back(s->num_body_tris_);
    }
    if (instances_.front()->params_.feature_points)
      dbvh_builds_.reset(new typename Tree::BatchBuild(backend_, dbvh, swept, counts));
    sbvh_builds_.reset(new typename Tree::BatchBuild(backend_, sbvh, tris, counts));
  }

  // Each distinct garment's host work (its checks, topology and tables), on
  // the host's threads, before the pairs are made one by one; a garment that
  // fails a check is left to its first pair, which throws the error with the
  // pair's index.
  void build_distinct_garments(const std::vector<Garment>& garments, const SimParams& params) {
    try {
      params.validate();
    } catch (const InputError&) {
      return;  // the first pair says so
    }
    std::vector<const Garment*> distinct;
    for (const Garment& g : garments)
      if (std::none_of(distinct.begin(), distinct.end(), [&](const Garment* d) { return sim_detail::same_input(*d, g); }))
        distinct.push_back(&g);
    if (distinct.size() < 2) return;  // one garment: its first pair builds it
    using Built = typename Instance::BuiltGarment;
    std::vector<Built> built(distinct.size());
    std::vector<char> ok(distinct.size(), 0);
    const std::int64_t n = static_cast<std::int64_t>(distinct.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (std::int64_t i = 0; i < n; ++i) {
      try {
        built[i] = Instance::build_garment(*distinct[i], params);
        built[i].input = *distinct[i];
        ok[i] = 1;
      } catch (...) {  // the pair builds it again and throws
      }
    }
    for (std::size_t i = 0; i < built.size(); ++i)
      if (ok[i]) tables_.garments.push_back(std::move(built[i]));
  }

  // f(i) for every pair, on the host's threads; the error of the lowest
  // failing pair is thrown once all have run.
  template <class F>
  void run_on_host_for_each_pair(F&& f) {
    const std::int64_t n = static_cast<std::int64_t>(instances_.size());
    std::int64_t failed = n;
    std::string error;
#pragma omp parallel for schedule(dynamic, 4)
    for (std::int64_t i = 0; i < n; ++i) {
      try {
        f(static_cast<std::size_t>(i));
      } catch (const std::exception& e) {
#pragma omp critical(tryon_batch_error)
        if (i < failed) {
          failed = i;
          error = e.what();
        }
      }
    }
    if (failed < n) throw InputError("pair " + std::to_string(failed) + ": " + error);
  }

  // The frame, once the input (kFusedBodyInput: the poses; kFusedBodySkin:
  // the joints) is uploaded.
  void advance_fused(int input_phase) {
    for (auto& s : instances_) {
      ++s->frame_;
      s->stats_valid_ = false;
      s->stage_times_ = false;  // the batch's launches time no pair's stages
    }
    if constexpr (Backend::has_fused_path) {
      const auto r = instances_.front()->rebuilds_for(instances_.front()->frame_);
      const bool feature_points = instances_.front()->params_.feature_points;
      int before = input_phase | kFusedBodyPose;
      if (feature_points && !r.dbvh) before |= kFusedRefitDbvh;
      if (!r.sbvh) before |= kFusedRefitSbvh;
      const int n = size();
      // A graph for each kind of frame and input.
      const int kind = (r.dbvh ? 1 : 0) + (r.sbvh ? 2 : 0) + (input_phase == kFusedBodySkin ? 4 : 0);
      backend_.replay(graphs_[kind], [&] {
        if (!r.dbvh && !r.sbvh) {
          backend_.run_fused(programs_.data(), n, before | kFusedCloth, shared_bytes_, blocks_per_sm_, jacobi());
          return;
        }
        backend_.run_fused(programs_.data(), n, before, shared_bytes_, blocks_per_sm_, jacobi());
        if (r.dbvh) dbvh_builds_->build();
        if (r.sbvh) sbvh_builds_->build();
        backend_.run_fused(programs_.data(), n, kFusedCloth, shared_bytes_, blocks_per_sm_, jacobi());
      });
    }
    backend_.record(frame_events_[1]);
    timed_ = true;
  }

  using Tree = typename Instance::BvhType;

  Backend backend_;  // shared by the pairs: declared first, destroyed last
  typename Instance::KnownTables tables_;  // the distinct tables, shared by the pairs
  std::vector<std::unique_ptr<Instance>> instances_;
  std::unique_ptr<typename Tree::BatchBuild> dbvh_builds_, sbvh_builds_;  // the fused path's rebuilds
  std::vector<int> input_offsets_, joint_offsets_;  // pair i's body vertices and joints in the packed inputs
  std::vector<Vec3> packed_host_;
  std::vector<JointTransform> packed_joints_host_;
  typename Backend::template Buffer<Vec3> packed_;
  typename Backend::template Buffer<JointTransform> packed_joints_;
  typename Backend::template Buffer<FusedProgram> programs_;
  std::size_t shared_bytes_ = 0;
  int blocks_per_sm_ = 1;
  bool fused_ = false, timed_ = false;
  sim_detail::MarkCounter<Backend> counter_;  // counts(), set up on its first call
  std::vector<FrameCounts> counts_;
  bool counter_ready_ = false;
  typename Backend::Event frame_events_[2];
  typename Backend::Graph graphs_[8];  // by the trees a frame rebuilds (1, 2) and the input (4)
};

}  // namespace tryon
