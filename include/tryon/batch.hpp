// BatchSimulator: many independent (garment, body) pairs stepped together,
// with one set of parameters. Each pair is a Simulator of its own (same
// results as a single run), on one shared backend.
//
// On a GPU backend with the fused path, a frame of the whole batch is one
// copy of every body pose and one kernel launch, one thread block per pair
// (tryon/cloth/frame.hpp, FusedFrame); frames that rebuild a tree run the
// part before the rebuild as one launch, the rebuilds pair by pair, then the
// cloth as one launch; each kind of frame is captured into a CUDA graph.
// Elsewhere (the CPU backend, SimParams::frame_path = multi_kernel, or a
// garment too large for a block) each pair runs its own frame in turn.
#pragma once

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
    instances_.reserve(garments.size());
    for (std::size_t i = 0; i < garments.size(); ++i) {
      try {
        instances_.emplace_back(new Instance(garments[i], bodies[i], params, backend_));
      } catch (const InputError& e) {
        throw InputError("BatchSimulator: pair " + std::to_string(i) + ": " + e.what());
      }
    }
    input_offsets_.push_back(0);
    for (const auto& s : instances_) input_offsets_.push_back(input_offsets_.back() + s->num_body_vertices_);
    packed_host_.resize(input_offsets_.back());
    packed_.resize(input_offsets_.back());
    fused_ = true;
    for (const auto& s : instances_) fused_ = fused_ && s->fused_;
    if constexpr (Backend::has_fused_path) {
      if (fused_) {
        std::vector<FusedProgram> programs;
        for (std::size_t i = 0; i < instances_.size(); ++i) {
          programs.push_back(instances_[i]->fused_program(packed_.data() + input_offsets_[i]));
          shared_bytes_ = std::max(shared_bytes_, instances_[i]->fused_shared_bytes_);
        }
        programs_.upload(programs);
      }
    }
  }

  int size() const { return static_cast<int>(instances_.size()); }
  Instance& operator[](int i) { return *instances_.at(static_cast<std::size_t>(i)); }
  const Instance& operator[](int i) const { return *instances_.at(static_cast<std::size_t>(i)); }
  // Whether the batch runs as one launch a stage (else pair by pair).
  bool fused() const { return fused_; }
  int frame() const { return instances_.front()->frame(); }
  Backend& backend() { return backend_; }

  // Advances every pair by one frame; bodies_k[i] is body i at pose k.
  void step(const std::vector<MatrixX3f>& bodies_k) {
    if (bodies_k.size() != instances_.size())
      throw InputError("BatchSimulator::step: " + std::to_string(bodies_k.size()) + " poses for " +
                       std::to_string(instances_.size()) + " pairs");
    if (!fused_) {
      for (std::size_t i = 0; i < instances_.size(); ++i) instances_[i]->step(bodies_k[i]);
      return;
    }
    for (std::size_t i = 0; i < instances_.size(); ++i) {
      Instance& s = *instances_[i];
      s.load_pose(bodies_k[i], "BatchSimulator::step");
      std::copy(s.body_vertices_host_.begin(), s.body_vertices_host_.end(),
                packed_host_.begin() + input_offsets_[i]);
    }
    backend_.record(frame_events_[0]);
    backend_.upload_async(packed_.data(), packed_host_.data(), packed_host_.size());
    for (auto& s : instances_) {
      ++s->frame_;
      s->stats_valid_ = false;
      s->stage_times_ = false;  // the batch's launches time no pair's stages
    }
    advance_fused();
    backend_.record(frame_events_[1]);
    timed_ = true;
  }

  // Device time of the last fused frame of the whole batch, from the pose
  // upload to the end (synchronizes); 0 when the batch runs pair by pair.
  double last_frame_ms() { return timed_ ? backend_.elapsed_ms(frame_events_[0], frame_events_[1]) : 0.0; }

  // Advances every pair of skinned bodies by one frame (pair by pair).
  void step_skinned(const std::vector<std::vector<JointTransform>>& joints) {
    if (joints.size() != instances_.size())
      throw InputError("BatchSimulator::step_skinned: " + std::to_string(joints.size()) + " joint sets for " +
                       std::to_string(instances_.size()) + " pairs");
    for (std::size_t i = 0; i < instances_.size(); ++i) instances_[i]->step_skinned(joints[i]);
  }

 private:
  void advance_fused() {
    if constexpr (Backend::has_fused_path) {
      const auto r = instances_.front()->rebuilds_for(instances_.front()->frame_);
      const bool feature_points = instances_.front()->params_.feature_points;
      int before = kFusedBodyInput | kFusedBodyPose;
      if (feature_points && !r.dbvh) before |= kFusedRefitDbvh;
      if (!r.sbvh) before |= kFusedRefitSbvh;
      const int n = size();
      backend_.replay(graphs_[(r.dbvh ? 1 : 0) + (r.sbvh ? 2 : 0)], [&] {
        if (!r.dbvh && !r.sbvh) {
          backend_.run_fused(programs_.data(), n, before | kFusedCloth, shared_bytes_);
          return;
        }
        backend_.run_fused(programs_.data(), n, before, shared_bytes_);
        for (auto& s : instances_) {
          if (r.dbvh) s->update_tree(s->dbvh_, true, s->swept_boxes_.data());
          if (r.sbvh) s->update_tree(s->sbvh_, true, s->tri_boxes_.data());
        }
        backend_.run_fused(programs_.data(), n, kFusedCloth, shared_bytes_);
      });
    }
  }

  Backend backend_;  // shared by the pairs: declared first, destroyed last
  std::vector<std::unique_ptr<Instance>> instances_;
  std::vector<int> input_offsets_;  // pair i's body vertices in the packed input
  std::vector<Vec3> packed_host_;
  typename Backend::template Buffer<Vec3> packed_;
  typename Backend::template Buffer<FusedProgram> programs_;
  std::size_t shared_bytes_ = 0;
  bool fused_ = false, timed_ = false;
  typename Backend::Event frame_events_[2];
  typename Backend::Graph graphs_[4];  // by the trees a frame rebuilds, as in Simulator
};

}  // namespace tryon
