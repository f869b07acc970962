// The stages of one frame as sequences of per-element functions, written once
// and run by an executor. Three executors exist:
//  - LaunchExec (here): each stage is one Backend::for_each over its elements
//    (the CPU backend's loops; on the GPU, one kernel launch per stage), or
//    one Backend::for_each_lanes for a stage whose function uses lanes.
//  - the CUDA backend's BlockExec (backends/cuda): one GPU thread block runs
//    every stage of a garment, with a barrier between stages, and the cloth
//    positions in shared memory (the fused path of a batch).
//  - the CUDA backend's ClusterExec: the same on one thread-block cluster,
//    the positions in global memory (the fused path of a single garment).
// An executor provides for_each(n, f), for_each_colour(offsets, colours, f),
// fork_join(side, main) (two sequences of
// stages that touch different data: side(ex) and main(ex), on two streams
// where the backend has them) and has_second_stream (false: fork_join runs
// one after the other, and ClothFrame arranges a query that does not wait
// in one sequence instead).
#pragma once

#include <type_traits>
#include <vector>

#include "tryon/cloth/kernels.hpp"
#include "tryon/skinning.hpp"

namespace tryon {

// The counts of a frame, made outside it when asked (Simulator::stats,
// BatchSimulator::counts): the cloth vertices that were feature points
// (hit triangle >= 0) and those in contact after the last iteration
// (contact triangle >= 0). One garment is one segment of
// Backend::reduce_segments, so a batch's pairs are counted in one launch.
struct FrameCounts {
  int feature_points, contacts;
};
struct AddFrameCounts {
  TRYON_HD FrameCounts operator()(const FrameCounts& a, const FrameCounts& b) const {
    return {a.feature_points + b.feature_points, a.contacts + b.contacts};
  }
};
struct GarmentMarks {
  const int* hit;      // a vertex's feature-point triangle, or -1
  const int* contact;  // its contact triangle, or -1
};
struct CountMarks {
  const GarmentMarks* garments;  // segment s: garments[s]'s vertices
  TRYON_HD FrameCounts operator()(int s, int i) const {
    const GarmentMarks g = garments[s];
    return {g.hit[i] >= 0 ? 1 : 0, g.contact[i] >= 0 ? 1 : 0};
  }
};

// Runs each stage as one Backend::for_each.
template <class Backend>
struct LaunchExec {
  static constexpr bool has_second_stream = true;  // the backend's fork_join
  Backend& backend;
  const std::vector<int>& colour_offsets;  // host copy, for the launch sizes

  template <class F>
  void for_each(int n, const F& f) {
    if constexpr (uses_lanes_v<F>)
      backend.for_each_lanes(static_cast<std::size_t>(n), f);
    else
      backend.for_each(static_cast<std::size_t>(n), f);
  }
  template <class F>
  void for_each_colour(const int*, int, const F& f) {
    backend.for_each_group(colour_offsets, f);
  }
  // side(*this) and main(*this), at once where the backend can (its
  // fork_join: two streams); neither may touch what the other writes.
  template <class Side, class Main>
  void fork_join(const Side& side, const Main& main) {
    backend.fork_join([&] { side(*this); }, [&] { main(*this); });
  }
};

// The body at pose k (in `cur`, pose k-1 in `prev`): the swept boxes of the
// D-BVH, then normals, the triangles' records and boxes for the S-BVH. The
// trees themselves are built or refitted by the BVH policy afterwards.
struct BodyPoseFrame {
  SweptBoxes swept;  // skipped when feature points are off
  FaceNormals face_normals;
  VertexNormals vertex_normals;
  BodyTriangles triangles;
  int num_tris, num_vertices;
  bool feature_points;

  TRYON_EXEC_TEMPLATE
  template <class Exec>
  TRYON_HD void swept_boxes(Exec& ex) const {
    if (feature_points) ex.for_each(num_tris, swept);
  }
  TRYON_EXEC_TEMPLATE
  template <class Exec>
  TRYON_HD void pose(Exec& ex) const {
    ex.for_each(num_tris, face_normals);
    ex.for_each(num_vertices, vertex_normals);
    ex.for_each(num_tris, triangles);
  }
};

// Which solver's stages a fused kernel holds: a kernel built for one solver
// needs fewer registers than one that can run either (ClothFrame::run).
enum class SolverStages { either, gauss_seidel, jacobi };

// Two per-element functions over the same elements, run as one stage: for
// each element i, first(i) then then(i). Only for parts that read and write
// nothing of another element that the other part writes, so the results are
// those of two stages; it saves a launch (or a barrier) and a pass over the
// element's state.
// With a group of lanes (a part that uses them, as ContactCandidates does),
// a part that does not runs on the group's first lane alone.
template <class First, class Then>
struct Chain {
  First first;
  Then then;
  static constexpr bool uses_lanes = uses_lanes_v<First> || uses_lanes_v<Then>;
  TRYON_HOT TRYON_HD void operator()(int i) const {
    first(i);
    then(i);
  }
  template <class Lanes>
  TRYON_HOT TRYON_HD void operator()(int i, const Lanes& lanes) const {
    run_part(first, i, lanes);
    if constexpr (uses_lanes_v<Then>) lanes.sync();  // its lanes read what the first lane wrote
    run_part(then, i, lanes);
  }

 private:
  template <class Part, class Lanes>
  TRYON_HOT TRYON_HD static void run_part(const Part& part, int i, const Lanes& lanes) {
    if constexpr (uses_lanes_v<Part>)
      part(i, lanes);
    else if (lanes.rank() == 0)
      part(i);
  }
};
template <class First, class Then>
TRYON_HD Chain<First, Then> chain(const First& first, const Then& then) {
  return Chain<First, Then>{first, then};
}

// The cloth part of a frame:
//   1. feature points (FeaturePoints on the D-BVH), or none: `drive`, which
//      needs the D-BVH alone, so that a backend may run it while the S-BVH
//      is updated (Simulator::advance);
//   2. once the S-BVH is up to date, `solve`: the attached vertices' places
//      (PlaceAttachments), each vertex's contact candidate on the S-BVH
//      (with Jacobi, and its prediction for the first substep);
//   3. `iterations` substeps: with Gauss-Seidel, Integrate, the constraint
//      colours (ProjectColour), TetherCollide; with Jacobi,
//      JacobiConstraintSteps and JacobiSubstep; with face collisions,
//      FaceCollide and FaceGather before TetherCollide or JacobiSubstep.
//      The candidates are found again `refreshes` times, before the last
//      iteration and every `spacing` back.
// The counts of feature points and contacts are not part of a frame:
// they are made from `hit_triangle` and `contact` when asked (FrameCounts).
// The per-vertex parts between two constraint stages (TetherCollide or
// JacobiSubstep, a refresh, the next Integrate) each read and write only
// their own vertex's state and the body (a tether's anchor is a fixed
// vertex, whose prediction reads neither), so they run as one stage.
// Walk: what the collision's walk keeps (WalkKeepsCorners, kernels.hpp).
template <class Integrator, class View, class Walk = WalkKeepsCorners>
struct ClothFrame {
  FeaturePoints<View> features;
  PlaceAttachments attachments;
  ContactCandidates<View> candidates;
  Integrate<Integrator> integrate;
  ProjectColour<Integrator> project;
  TetherCollide<Integrator, View, Walk> finish;  // Gauss-Seidel's last stage of a substep
  JacobiSubstep<Integrator, View, Walk> jacobi;
  const int* colour_offsets;  // backend memory, num_colours + 1 entries
  int num_colours, num_vertices, num_constraints, iterations, refreshes, spacing;
  bool feature_points, use_jacobi;
  FaceCollide<View> faces;  // both run when num_face_samples > 0 (SimParams::face_collisions)
  FaceGather face_gather;
  int num_face_samples;
  // A refresh started early (SimParams::refresh_lead): at most this many
  // iterations before the one it is for, its queries and answers here.
  int refresh_lead;
  RefreshQuery* refresh_queries;  // also the frame's first query's, when it lags
  int* refreshed;
  // The frame's first contact query answered beside its first this many
  // iterations (SimParams::first_query_lag): their collisions use last
  // frame's candidates until the last stage of iteration lag - 1 takes it.
  int first_query_lag;

  // The same frame with the positions read and written at `x` (the batch's
  // fused path points them at shared memory).
  TRYON_HD ClothFrame with_positions(Vec3* x) const {
    ClothFrame f = *this;
    f.features.x = f.integrate.x = f.project.x = f.finish.integrate.x = x;
    f.candidates.x = f.faces.x = f.face_gather.x = x;
    f.jacobi.integrate.x = f.jacobi.finish.integrate.x = x;
    return f;
  }

  // Whether the candidates are found again before iteration `it`: cloth
  // pushed during the frame onto another body part (an arm closing on the
  // torso) is then found there, where the walk from the old candidate
  // cannot reach.
  TRYON_HD bool refresh_before(int it) const {
    const int back = iterations - 1 - it;
    return refreshes > 0 && it > 0 && back % spacing == 0 && back / spacing < refreshes;
  }

  // How many iterations early the refresh before iteration `it` starts:
  // refresh_lead, but no earlier than after the first iteration, and after
  // the iteration that took the refresh before it.
  TRYON_HD int lead_of(int it) const {
    const int lead = refresh_lead < it - 1 ? refresh_lead : it - 1;
    return lead < spacing - 2 ? lead : (spacing - 2 > 0 ? spacing - 2 : 0);
  }
  // The largest refresh_lead that every refresh of the frame takes whole
  // (lead_of shortens a longer one); 0 without refreshes.
  TRYON_HD int largest_lead() const {
    int largest = -1;
    for (int r = 1; r < iterations; ++r) {
      if (!refresh_before(r)) continue;
      const int most = r - 1 < spacing - 2 ? r - 1 : spacing - 2;
      largest = largest < 0 || most < largest ? most : largest;
    }
    return largest > 0 ? largest : 0;
  }
  // The largest first_query_lag that the frame takes: its answers are taken
  // before the first refresh's queries start (they share their buffers) and
  // before the frame's last iteration.
  TRYON_HD int largest_first_query_lag() const {
    for (int r = 1; r < iterations; ++r)
      if (refresh_before(r)) return r - 1 - lead_of(r);
    return iterations > 1 ? iterations - 1 : 0;
  }
  TRYON_HD int first_query_lag_taken() const {
    const int most = largest_first_query_lag();
    return first_query_lag < most ? first_query_lag : most;
  }
  // The iteration whose refresh starts after iteration `it` ends (the next
  // one, without a lead), or -1.
  TRYON_HD int refresh_starting_after(int it) const {
    for (int r = it + 1; r < iterations && r <= it + 1 + refresh_lead; ++r)
      if (refresh_before(r) && r - 1 - lead_of(r) == it) return r;
    return -1;
  }
  // The same, where it starts early (lead_of > 0), or -1.
  TRYON_HD int refresh_started_after(int it) const {
    const int r = refresh_starting_after(it);
    return r > it + 1 ? r : -1;
  }

  // The whole cloth part. S fixes the solver at compile time (it must be
  // use_jacobi's); either: use_jacobi chooses. Faces false leaves the face
  // collisions out of the code (the fused kernels: their registers stay as
  // they were without them; SimParams::validate keeps face collisions off
  // those paths).
  TRYON_EXEC_TEMPLATE
  template <SolverStages S = SolverStages::either, bool Faces = true, class Exec>
  TRYON_HD void run(Exec& ex) const {
    drive(ex);
    solve<S, Faces>(ex);
  }

  // Step 1: it reads and writes only the free vertices' state, the body's
  // poses and the D-BVH.
  TRYON_EXEC_TEMPLATE
  template <class Exec>
  TRYON_HD void drive(Exec& ex) const {
    if (feature_points)
      ex.for_each(num_vertices, features);
    else
      ex.for_each(num_vertices, Fill<int>{features.hit_triangle, -1});
  }

  // Steps 2 and 3.
  TRYON_EXEC_TEMPLATE
  template <SolverStages S = SolverStages::either, bool Faces = true, class Exec>
  TRYON_HD void solve(Exec& ex) const {
    if constexpr (S == SolverStages::jacobi)
      jacobi_substeps<Faces>(ex);
    else if constexpr (S == SolverStages::gauss_seidel)
      gauss_seidel_substeps<Faces>(ex);
    else if (use_jacobi)
      jacobi_substeps<Faces>(ex);
    else
      gauss_seidel_substeps<Faces>(ex);
  }

 private:
  TRYON_EXEC_TEMPLATE
  template <bool Faces, class Exec>
  TRYON_HD void face_collisions(Exec& ex) const {
    if constexpr (Faces) {
      if (num_face_samples > 0) {
        ex.for_each(num_face_samples, faces);
        ex.for_each(num_vertices, face_gather);
      }
    }
  }

  // Each vertex's nearest body triangle within reach of the motion of the
  // `substeps_left` substeps to come.
  TRYON_HD ContactCandidates<View> candidates_for(int substeps_left) const {
    ContactCandidates<View> c = candidates;
    c.substeps = static_cast<float>(substeps_left);
    return c;
  }

  // A fixed vertex's place (PlaceAttachments) comes first in the first
  // stage: that stage's other parts read it for their own vertex only, and
  // a tether reads its anchor's in a later stage.
  TRYON_EXEC_TEMPLATE
  template <bool Faces, class Exec>
  TRYON_HD void gauss_seidel_substeps(Exec& ex) const {
    first_stage_then_substeps<Faces, false>(ex, integrate);
  }

  TRYON_EXEC_TEMPLATE
  template <bool Faces, class Exec>
  TRYON_HD void jacobi_substeps(Exec& ex) const {
    first_stage_then_substeps<Faces, true>(ex, jacobi.first_predictions());
  }

  // The frame's first stage, whose contact query is for every substep, then
  // `first` (the first integration or prediction); then the iterations.
  // When the query lags (first_query_lag), the first stage keeps the
  // queries, a branch answers them beside the first iterations, and the
  // last stage of iteration lag - 1 takes the answers.
  TRYON_EXEC_TEMPLATE
  template <bool Faces, bool Jacobi, class Exec, class First>
  TRYON_HD void first_stage_then_substeps(Exec& ex, const First& first) const {
    if constexpr (Exec::has_second_stream) {
      const int lag = first_query_lag_taken();
      if (lag > 0) {
        ex.for_each(num_vertices, chain(attachments, chain(start_query(iterations), first)));
        ex.fork_join(RefreshBranch{*this, iterations}, IterationsBranch<Faces, Jacobi>{*this, 0, lag - 1});
        take_refreshed<Jacobi>(ex, lag - 1);
      } else {
        ex.for_each(num_vertices, chain(attachments, chain(candidates_for(iterations), first)));
      }
      substeps<Faces, Jacobi>(ex, lag);
    } else {
      ex.for_each(num_vertices, chain(attachments, chain(start_query(iterations), first)));
      substeps_in_one_sequence<Faces, Jacobi>(ex);
    }
  }

  // The iterations from `from`, after the frame's first stage. Each is its
  // constraint stages, then its last stage. A refresh runs in the last
  // stage of the iteration before the one it is for, or starts early
  // (refresh_early).
  TRYON_EXEC_TEMPLATE
  template <bool Faces, bool Jacobi, class Exec>
  TRYON_HD void substeps(Exec& ex, int from) const {
    for (int it = from; it < iterations; ++it) {
      constraint_stages<Faces, Jacobi>(ex);
      const int early = refresh_started_after(it);
      if (early >= 0) {
        refresh_early<Faces, Jacobi>(ex, it, early);
        it = early;
        continue;
      }
      const bool refresh = it + 1 < iterations && refresh_before(it + 1);
      if constexpr (Jacobi) {
        if (refresh)
          ex.for_each(num_vertices, chain(jacobi, candidates_for(iterations - it - 1)));
        else
          ex.for_each(num_vertices, jacobi);
      } else if (it + 1 == iterations) {
        ex.for_each(num_vertices, finish);
      } else if (refresh) {
        ex.for_each(num_vertices, chain(chain(finish, candidates_for(iterations - it - 1)), integrate));
      } else {
        ex.for_each(num_vertices, chain(finish, integrate));
      }
    }
  }

  // The iterations on an executor with no second stream (the fused
  // kernels), with the results of substeps() and its branches. Every
  // contact query, the frame's first and each refresh, is kept where it
  // starts there (StartRefresh), answered in a stage of its own at the top
  // of the next iteration, and its answers copied in a stage of their own
  // before the end of the substep that takes them. The first query's, with
  // no lag, as with a lag of 1, which gives the same results: only the
  // colours or the Jacobi steps run between, and they read no candidate.
  // So the kernel holds one query and one or two ends of a substep,
  // whatever the lead and the lag, for a few small stages more a frame.
  TRYON_EXEC_TEMPLATE
  template <bool Faces, bool Jacobi, class Exec>
  TRYON_HD void substeps_in_one_sequence(Exec& ex) const {
    // Face collisions read the candidates between a query and its take.
    static_assert(!Faces, "the fused kernels have no face collisions");
    const int lag = first_query_lag_taken();
    const int first_taken = lag > 0 ? lag - 1 : 0;
    const FinishRefresh<View> answer{candidates, refresh_queries, refreshed};
    for (int it = 0; it < iterations; ++it) {
      if (it == 0 || refresh_starting_after(it - 1) >= 0) ex.for_each(num_vertices, answer);
      constraint_stages<Faces, Jacobi>(ex);
      if (it == first_taken || refresh_before(it))
        ex.for_each(num_vertices, TakeRefreshed{refreshed, candidates.candidate});
      const bool starts = refresh_starting_after(it) >= 0;
      if (Jacobi || starts || it + 1 == iterations)
        ex.for_each(num_vertices, substep_end<Jacobi>());
      else
        ex.for_each(num_vertices, then_next<Jacobi>(substep_end<Jacobi>()));
      if (starts) {
        ex.for_each(num_vertices, start_query(iterations - it - 1));
        if (!Jacobi) ex.for_each(num_vertices, integrate);  // after the start: it keeps the end's positions
      }
    }
  }

  // The constraints' stages of an iteration: Jacobi's steps, or
  // Gauss-Seidel's colours; then the face collisions.
  TRYON_EXEC_TEMPLATE
  template <bool Faces, bool Jacobi, class Exec>
  TRYON_HD void constraint_stages(Exec& ex) const {
    if constexpr (Jacobi)
      ex.for_each(num_constraints, jacobi.constraint_steps());
    else
      ex.for_each_colour(colour_offsets, num_colours, project);
    face_collisions<Faces>(ex);  // Jacobi: from the predictions, as the steps
  }

  // The solver's per-vertex end of a substep: its tether and collision.
  template <bool Jacobi>
  TRYON_HD const auto& substep_end() const {
    if constexpr (Jacobi)
      return jacobi;
    else
      return finish;
  }

  // `end` followed, with Gauss-Seidel, by the next iteration's integration
  // in the same stage: the last stage of an iteration but the frame's last.
  template <bool Jacobi, class End>
  TRYON_HD auto then_next(const End& end) const {
    if constexpr (Jacobi)
      return end;
    else
      return chain(end, integrate);
  }

  // The refresh for iteration `early`, started after iteration `it`: the
  // queries start in the last stage of `it`, are answered on a branch
  // beside the iterations between, and the last stage of `early` takes
  // the answers.
  TRYON_EXEC_TEMPLATE
  template <bool Faces, bool Jacobi, class Exec>
  TRYON_HD void refresh_early(Exec& ex, int it, int early) const {
    const int substeps_left = iterations - it - 1;
    ex.for_each(num_vertices, then_next<Jacobi>(chain(substep_end<Jacobi>(), start_query(substeps_left))));
    ex.fork_join(RefreshBranch{*this, substeps_left}, IterationsBranch<Faces, Jacobi>{*this, it + 1, early});
    take_refreshed<Jacobi>(ex, early);
  }

  // The last stage of iteration `it`, with the answers of a query started
  // before it as the candidates.
  TRYON_EXEC_TEMPLATE
  template <bool Jacobi, class Exec>
  TRYON_HD void take_refreshed(Exec& ex, int it) const {
    const auto take = chain(TakeRefreshed{refreshed, candidates.candidate}, substep_end<Jacobi>());
    if (!Jacobi && it + 1 == iterations)
      ex.for_each(num_vertices, take);
    else
      ex.for_each(num_vertices, then_next<Jacobi>(take));
  }

  // The queries of a refresh, or of the frame's first query, kept where
  // they start, with `substeps_left` substeps to come.
  TRYON_HD StartRefresh<View> start_query(int substeps_left) const {
    return StartRefresh<View>{candidates_for(substeps_left), refresh_queries, refreshed};
  }

  // The branches of a query that does not wait: its answers, and the
  // iterations from `from` up to the last stage of iteration `to`, which
  // takes them.
  struct RefreshBranch {
    const ClothFrame& frame;
    int substeps_left;
    TRYON_EXEC_TEMPLATE
    template <class Exec>
    TRYON_HD void operator()(Exec& ex) const {
      const StartRefresh<View> s = frame.start_query(substeps_left);
      ex.for_each(frame.num_vertices, FinishRefresh<View>{s.candidates, frame.refresh_queries, frame.refreshed});
    }
  };
  template <bool Faces, bool Jacobi>
  struct IterationsBranch {
    const ClothFrame& frame;
    int from, to;
    TRYON_EXEC_TEMPLATE
    template <class Exec>
    TRYON_HD void operator()(Exec& ex) const {
      for (int it = from; it < to; ++it) {  // none is the frame's last
        frame.template constraint_stages<Faces, Jacobi>(ex);
        ex.for_each(frame.num_vertices, frame.template then_next<Jacobi>(frame.template substep_end<Jacobi>()));
      }
      frame.template constraint_stages<Faces, Jacobi>(ex);
    }
  };
};

// The body's next pose from a packed input (the batch uploads every body in
// one copy): pose k becomes k-1, the input becomes pose k.
struct NextPose {
  const Vec3* input;
  Vec3* prev;
  Vec3* cur;
  TRYON_HD void operator()(int i) const {
    prev[i] = cur[i];
    cur[i] = input[i];
  }
};

// The body's next pose skinned from joint transforms (the batch uploads
// every body's joints in one copy): pose k becomes k-1, skin.out pose k.
struct SkinNextPose {
  SkinVertices skin;
  Vec3* prev;
  TRYON_HD void operator()(int i) const {
    prev[i] = skin.out[i];
    skin(i);
  }
};

// What the fused path runs, phase by phase, for one garment on one body: a
// whole frame when both trees are refitted, or the part before and the part
// after the trees' rebuild.
enum FusedPhase : int {
  kFusedBodyInput = 1,  // NextPose (batches)
  kFusedBodyPose = 2,   // swept boxes, normals, triangle boxes
  kFusedRefitDbvh = 4,
  kFusedRefitSbvh = 8,
  kFusedCloth = 16,     // ClothFrame
  kFusedBodySkin = 32,  // SkinNextPose (batches of skinned bodies)
};

template <class Integrator, class View, class Refit>
struct FusedFrame {
  NextPose input;
  SkinNextPose skinned;  // skin.bind null: the body has no skin
  BodyPoseFrame body;
  Refit dbvh_refit, sbvh_refit;
  // The fused kernels take the most registers of any of their stages: the
  // walk that holds fewer (WalkReloadsCorners).
  ClothFrame<Integrator, View, WalkReloadsCorners> cloth;

  // x_fast: where the cloth phase keeps the positions (shared memory); the
  // caller copies them in before and out after.
  TRYON_EXEC_TEMPLATE
  template <SolverStages S = SolverStages::either, class Exec>
  TRYON_HD void run(Exec& ex, int phases, Vec3* x_fast) const {
    if (phases & kFusedBodyInput) ex.for_each(body.num_vertices, input);
    if (phases & kFusedBodySkin) ex.for_each(body.num_vertices, skinned);
    if (phases & kFusedBodyPose) {
      body.swept_boxes(ex);
      if (phases & kFusedRefitDbvh) dbvh_refit.run(ex);
      body.pose(ex);
      if (phases & kFusedRefitSbvh) sbvh_refit.run(ex);
    }
    if (phases & kFusedCloth) cloth.with_positions(x_fast).template run<S, false>(ex);
  }
  TRYON_HD Vec3* positions() const { return cloth.integrate.x; }
  TRYON_HD int num_vertices() const { return cloth.num_vertices; }
};

}  // namespace tryon
