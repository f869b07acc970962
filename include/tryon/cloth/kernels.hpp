// Per-element functions of the simulator, written once for every backend.
// Each struct is a view of raw pointers with a host/device operator()(i).
#pragma once

#include <cfloat>

#include "tryon/bvh/bvh_view.hpp"
#include "tryon/cloth/model.hpp"

namespace tryon {

// A body triangle at the current pose with what a contact with it needs:
// its corners, the pseudo-normals of its seven features (they decide inside
// from outside) and its neighbours. Gathered once a frame (BodyTriangles), so
// that a contact reads one record instead of following triangle -> corners ->
// normal -> neighbour, a chain of dependent loads that bounds the GPU's
// per-vertex stages.
//
// The record is made of 16-byte aligned parts, each one vector load on a
// GPU where a Vec3 is three: the contacts read these records at scattered
// triangles, and there each load is a separate memory transaction.
struct alignas(16) Vec3Int {
  Vec3 v;
  int i;
};
static_assert(sizeof(Vec3Int) == 16, "Vec3Int: one 16-byte load");

struct alignas(16) BodyTriangle {
  Vec3Int corner[3];  // .v: corners a, b, c; .i: the triangles across ab, bc, ca (-1 on a border)
  Vec3Int normal[7];  // .v: by TriangleFeature: face, vertices a, b, c, edges ab, bc, ca; .i: 0
  TRYON_HD int neighbor(int k) const { return corner[k].i; }
};

// The body at one pose, as the contacts see it.
struct BodyView {
  const BodyTriangle* triangles;
  int num_tris;
};

// ---------------------------------------------------------------- body pose
struct FaceNormals {
  const Vec3* verts;
  const Tri* tris;
  Vec3* out;
  TRYON_HD void operator()(int t) const {
    const Tri f = tris[t];
    out[t] = triangle_normal(verts[f.a], verts[f.b], verts[f.c]);
  }
};

// Angle-weighted pseudo-normal of each vertex (Baerentzen and Aanaes 2005),
// gathered over the vertex's triangles in a fixed order.
struct VertexNormals {
  const Vec3* verts;
  const Tri* tris;
  const Vec3* face_normals;
  const int* offsets;
  const int* corners;
  Vec3* out;
  TRYON_HD void operator()(int v) const {
    Vec3 sum{0.f, 0.f, 0.f};
    for (int k = offsets[v]; k < offsets[v + 1]; ++k) {
      const int t = corners[k] / 3, c = corners[k] % 3;
      const Tri f = tris[t];
      const int idx[3] = {f.a, f.b, f.c};
      const float angle = corner_angle(verts[idx[c]], verts[idx[(c + 1) % 3]], verts[idx[(c + 2) % 3]]);
      sum += face_normals[t] * angle;
    }
    out[v] = normalize_or_zero(sum);
  }
};

// Per triangle, after the face and vertex normals: its BodyTriangle (an
// edge's pseudo-normal is the mean of the normals of the two triangles that
// share it) and its box for the S-BVH.
struct BodyTriangles {
  const Vec3* verts;
  const Tri* tris;
  const Vec3* face_normals;
  const Vec3* vertex_normals;
  const int* edge_neighbor;  // 3 per triangle
  BodyTriangle* out;
  Aabb* boxes;
  TRYON_HD void operator()(int t) const {
    const Tri f = tris[t];
    BodyTriangle r;
    const Vec3 corner[3] = {verts[f.a], verts[f.b], verts[f.c]};
    const Vec3 n = face_normals[t];
    r.normal[static_cast<int>(TriangleFeature::face)] = Vec3Int{n, 0};
    r.normal[static_cast<int>(TriangleFeature::vertex_a)] = Vec3Int{vertex_normals[f.a], 0};
    r.normal[static_cast<int>(TriangleFeature::vertex_b)] = Vec3Int{vertex_normals[f.b], 0};
    r.normal[static_cast<int>(TriangleFeature::vertex_c)] = Vec3Int{vertex_normals[f.c], 0};
    for (int k = 0; k < 3; ++k) {
      const int nb = edge_neighbor[3 * t + k];
      r.corner[k] = Vec3Int{corner[k], nb};
      r.normal[static_cast<int>(TriangleFeature::edge_ab) + k] =
          Vec3Int{nb >= 0 ? normalize_or_zero(n + face_normals[nb]) : n, 0};
    }
    out[t] = r;
    boxes[t] = triangle_aabb(corner[0], corner[1], corner[2]);
  }
};

struct SweptBoxes {
  const Vec3* prev;
  const Vec3* cur;
  const Tri* tris;
  float inflate_by;
  Aabb* out;
  TRYON_HD void operator()(int t) const {
    const Tri f = tris[t];
    out[t] = inflate(swept_triangle_aabb(prev[f.a], prev[f.b], prev[f.c], cur[f.a], cur[f.b], cur[f.c]), inflate_by);
  }
};

// ---------------------------------------------------------------- body distance
struct BodyContact {
  int tri;          // -1: no triangle within the radius
  float distance;   // signed: negative inside the body
  Vec3 point;       // closest point on the body
  Vec3 normal;      // pseudo-normal at that point (outward)
  TriangleFeature feature;  // the part of the triangle that point lies on
};

TRYON_INLINE float point_triangle_distance2(const BodyView& body, int t, Vec3 p) {
  const BodyTriangle& tri = body.triangles[t];
  const Vec3Int a = tri.corner[0], b = tri.corner[1], c = tri.corner[2];
  return length_squared(p - closest_point_on_triangle(p, a.v, b.v, c.v).point);
}

// A body triangle's corners, with the triangles across its edges: loaded
// once, and then read from registers by its contact and by the walk.
struct TriangleCorners {
  Vec3Int corner[3];
  TRYON_HD int neighbor(int k) const { return corner[k].i; }
};
TRYON_INLINE TriangleCorners load_corners(const BodyView& body, int t) {
  const BodyTriangle& tri = body.triangles[t];
  return TriangleCorners{{tri.corner[0], tri.corner[1], tri.corner[2]}};
}

// Signed distance to body triangle t from p's closest point cp on it, with
// the pseudo-normal of cp's feature.
TRYON_INLINE BodyContact contact_at(const BodyView& body, int t, const ClosestPoint& cp, Vec3 p) {
  const Vec3 n = Vec3Int(body.triangles[t].normal[static_cast<int>(cp.feature)]).v;
  const float d = length(p - cp.point);
  return BodyContact{t, dot(p - cp.point, n) < 0.f ? -d : d, cp.point, n, cp.feature};
}
// The same, t's corners being k.
TRYON_INLINE BodyContact triangle_contact(const BodyView& body, int t, const TriangleCorners& k, Vec3 p) {
  return contact_at(body, t, closest_point_on_triangle(p, k.corner[0].v, k.corner[1].v, k.corner[2].v), p);
}
TRYON_INLINE BodyContact triangle_contact(const BodyView& body, int t, Vec3 p) {
  return triangle_contact(body, t, load_corners(body, t), p);
}

// Nearest body triangle within `radius`, and p's signed distance to the body.
// The sign comes from the angle-weighted pseudo-normal of the closest feature,
// which is exact at edges and vertices of a closed mesh.
template <class View>
TRYON_HD BodyContact body_contact(const BodyView& body, const View& bvh, Vec3 p, float radius) {
  const float r2 = radius < FLT_MAX ? radius * radius : FLT_MAX;
  const Nearest hit = query_nearest(bvh, p, r2, [&](int t) { return point_triangle_distance2(body, t, p); });
  if (hit.prim < 0) return BodyContact{-1, FLT_MAX, p, Vec3{0.f, 0.f, 0.f}, TriangleFeature::face};
  return triangle_contact(body, hit.prim, p);
}

// ---------------------------------------------------------------- feature points
// Step 1 of a frame (local driving): a cloth vertex inside the prism that a
// body triangle sweeps from pose k-1 to k is hit by it. Among such triangles
// the one nearest to the vertex's old position wins (ties: lower index). The
// vertex is carried with the triangle: Eq. 1 projects p(k-1) along the normal
// onto T(k-1) for barycentric theta, Eq. 2 places
// p(k) = sum(theta * v(k)) + dist * n(k), with dist at least the thickness.
// x_prev moves by the same amount, so the vertex keeps its velocity.
template <class View>
struct FeaturePoints {
  Vec3* x;
  Vec3* x_prev;
  const float* inv_mass;
  const Vec3* body_prev;
  const Vec3* body_cur;
  const Tri* tris;
  View dbvh;
  float thickness;
  int* hit_triangle;  // per vertex: the driving triangle, or -1
  // A backend may run each vertex's query on several threads (OneLane).
  static constexpr bool uses_lanes = true;
  template <class Lanes>
  TRYON_HD void operator()(int i, const Lanes& lanes) const {
    if (inv_mass[i] == 0.f) {
      if (lanes.rank() == 0) hit_triangle[i] = -1;
      return;
    }
    const Vec3 p = x[i];
    int best = -1;
    float best_h = 0.f;
    query_point(
        dbvh, p,
        [&](int t) {
          const Tri f = tris[t];
          float h;
          if (in_swept_prism(p, body_prev[f.a], body_prev[f.b], body_prev[f.c], body_cur[f.a], body_cur[f.b],
                             body_cur[f.c], thickness, h)) {
            if (best < 0 || fabsf(h) < fabsf(best_h) || (fabsf(h) == fabsf(best_h) && t < best)) {
              best = t;
              best_h = h;
            }
          }
          return true;
        },
        lanes);
    if constexpr (Lanes::size > 1) {
      // Each lane's best is of the triangles it visited; the order above,
      // (|h|, index), is a key's order, so the smallest key is the one
      // lane's choice. Its h comes from the lane that found it.
      const unsigned long long none = ~0ull;
      const unsigned long long own =
          best < 0 ? none
                   : (static_cast<unsigned long long>(bvh_detail::distance_bits(fabsf(best_h))) << 32) |
                         static_cast<unsigned>(best);
      const unsigned long long key = lanes.min(own);
      if (key == none) {
        best = -1;
      } else {
        const int finder = lanes.nth_lane(lanes.ballot(own == key), 0);
        best_h = lanes.shuffle(best_h, finder);
        best = static_cast<int>(static_cast<unsigned>(key));
      }
    }
    if (lanes.rank() != 0) return;  // lane 0 writes the vertex
    hit_triangle[i] = -1;
    if (best < 0) return;
    const Tri f = tris[best];
    float u, v, w;
    if (!project_barycentric(p, body_prev[f.a], body_prev[f.b], body_prev[f.c], u, v, w)) return;
    const Vec3 n1 = triangle_normal(body_cur[f.a], body_cur[f.b], body_cur[f.c]);
    const float dist = fmaxf(best_h, thickness);
    const Vec3 target = body_cur[f.a] * u + body_cur[f.b] * v + body_cur[f.c] * w + n1 * dist;
    const Vec3 moved = target - p;
    x[i] = target;
    x_prev[i] = x_prev[i] + moved;
    hit_triangle[i] = best;
  }
  TRYON_HD void operator()(int i) const { (*this)(i, OneLane{}); }
};

// ---------------------------------------------------------------- the iterations
// Where each attached vertex is at this frame's body pose, once a frame
// (the body does not move during a frame's iterations): the substeps then
// read a fixed vertex's place with one load (Integrate::predicted), not
// through its attachment, triangle and corners. Pinned vertices keep the
// place they were given.
struct PlaceAttachments {
  const Attachment* attach;  // per vertex; triangle -1 when not attached
  const Vec3* body_verts;
  const Tri* body_tris;
  const Vec3* body_face_normals;
  Vec3* fixed_target;
  TRYON_HOT TRYON_HD void operator()(int i) const {
    const Attachment a = attach[i];
    if (a.triangle < 0) return;
    const Tri f = body_tris[a.triangle];
    fixed_target[i] = body_verts[f.a] * a.u + body_verts[f.b] * a.v + body_verts[f.c] * a.w +
                      body_face_normals[a.triangle] * a.offset;
  }
};

// Integration of one iteration (substep h): Verlet prediction for free
// vertices, exact placement for pinned and attached ones.
template <class Integrator>
struct Integrate {
  Vec3* x;
  Vec3* x_prev;
  const float* inv_mass;
  const Vec3* fixed_target;  // per vertex; where a pinned or attached (PlaceAttachments) vertex is
  Vec3 gravity;
  float h;
  float velocity_keep;  // 1 - damping over this substep
  // Where vertex i is after this substep's prediction, from x and x_prev.
  // All four loads are issued at once (the free and the fixed case chosen
  // after), not the positions after the mass: one wait instead of two.
  TRYON_HOT TRYON_HD Vec3 predicted(int i) const {
    const float w = inv_mass[i];
    const Vec3 xi = x[i], xp = x_prev[i], fixed = fixed_target[i];
    return w == 0.f ? fixed : Integrator::predict(xi, xp, gravity, h, velocity_keep);
  }
  // Pinned and attached vertices are placed with no velocity.
  TRYON_HOT TRYON_HD void operator()(int i) const {
    const Vec3 p = predicted(i);
    x_prev[i] = inv_mass[i] == 0.f ? p : x[i];
    x[i] = p;
  }
};

// The Lagrange step of a constraint whose ends are at end0 and end1, w_sum
// the sum of its vertices' inverse masses times their squared weights: the
// first end's vertices move by dir * (lambda * weight * w), the second's by
// -dir * (...). lambda is 0 where the constraint cannot act (no free vertex,
// or the ends coincide).
struct ConstraintStep {
  Vec3 dir;
  float lambda;
  float strength;  // the share of the violation that the step removes, in [0, 1]

  template <class Integrator>
  TRYON_HOT TRYON_HD static ConstraintStep between(Vec3 end0, Vec3 end1, float w_sum, float rest, float stiffness,
                                                   float compliance, float h, float relaxation) {
    const Vec3 d = end0 - end1;
    const float len = length(d);
    if (!(w_sum > 0.f) || !(len > 1e-12f)) return ConstraintStep{Vec3{0.f, 0.f, 0.f}, 0.f, 0.f};
    return ConstraintStep{d * (1.f / len),
                          relaxation * Integrator::correction(len - rest, w_sum, stiffness, compliance, h),
                          -Integrator::correction(1.f, w_sum, stiffness, compliance, h) * w_sum};
  }
  // A general constraint k with its vertices at p[slot] and inverse masses
  // w[slot] (slots 0, 1: the first end).
  template <class Integrator>
  TRYON_HOT TRYON_HD static ConstraintStep of(const DistanceConstraint& k, const Vec3* p, const float* w,
                                              float stiffness, float compliance, float h, float relaxation) {
    Vec3 end0{0.f, 0.f, 0.f}, end1{0.f, 0.f, 0.f};
    float w_sum = 0.f;
    for (int s = 0; s < 4; ++s) {
      if (k.v[s] < 0) continue;
      if (s < 2) end0 += p[s] * k.weight[s]; else end1 += p[s] * k.weight[s];
      w_sum += w[s] * k.weight[s] * k.weight[s];
    }
    return between<Integrator>(end0, end1, w_sum, k.rest, stiffness, compliance, h, relaxation);
  }
};

// Projects constraint c. The caller runs one colour at a time: no two
// constraints of a colour share a vertex, so each writes its vertices'
// positions directly, without atomics, and the result does not depend on the
// order of the threads.
template <class Integrator>
struct ProjectColour {
  Vec3* x;
  const float* inv_mass;  // a general constraint's vertices'
  const PackedConstraint* constraints;
  const ColourWeights* weights;       // per constraint, beside constraints
  const DistanceConstraint* general;  // PackedConstraint::general_index
  float h;
  float relaxation;
  TRYON_HOT TRYON_HD void operator()(int i) const {
    const PackedConstraint k = constraints[i];
    const ColourWeights kw = weights[i];
    const float stiffness = kw.stiffness, compliance = kw.compliance;
    if (k.is_pair()) {
      // The general path below gives the same numbers, with more loads.
      const float wa = kw.wa, wb = kw.wb;
      const Vec3 pa = x[k.a], pb = x[k.b];
      const ConstraintStep step =
          ConstraintStep::between<Integrator>(pa, pb, wa + wb, k.rest, stiffness, compliance, h, relaxation);
      if (step.lambda == 0.f) return;
      x[k.a] = pa + step.dir * (step.lambda * wa);
      x[k.b] = pb + step.dir * (-step.lambda * wb);
      return;
    }
    const DistanceConstraint g = general[k.general_index()];
    Vec3 p[4] = {};
    float w[4] = {};
    for (int s = 0; s < 4; ++s)
      if (g.v[s] >= 0) {
        p[s] = x[g.v[s]];
        w[s] = inv_mass[g.v[s]];
      }
    const ConstraintStep step = ConstraintStep::of<Integrator>(g, p, w, stiffness, compliance, h, relaxation);
    if (step.lambda == 0.f) return;
    for (int s = 0; s < 4; ++s) {
      if (g.v[s] < 0) continue;
      const float sign = s < 2 ? 1.f : -1.f;
      x[g.v[s]] = p[s] + step.dir * (sign * step.lambda * g.weight[s] * w[s]);
    }
  }
};

// A long-range attachment: p, no farther from its anchor than rest. Only
// the free vertex moves (the anchor is fixed), so vertices do not conflict,
// and the support of pins and attachments reaches the whole garment in one
// pass instead of one edge per iteration.
TRYON_INLINE Vec3 tethered(Vec3 p, Vec3 anchor, float rest) {
  const Vec3 d = p - anchor;
  const float len = length(d);
  return len > rest ? anchor + d * (rest / len) : p;
}

// Once per frame, after the S-BVH: each cloth vertex's nearest body triangle
// within reach, the candidate that the iterations collide with. The body is
// static during the iterations, so one query a frame replaces one per
// iteration; the reach grows with the vertex's speed, so that a vertex falling
// fast still finds the surface that it will reach within this frame.
// A feature point's jump (FeaturePoints moves x_prev with x) is not in that
// speed: a hand can carry it centimetres, into another part deeper than the
// reach. For a feature point the search reaches as far as its previous
// candidate, which bounds the nearest triangle.
template <class View>
struct ContactCandidates {
  const Vec3* x;
  const Vec3* x_prev;
  const float* inv_mass;
  const Attachment* attach;  // attached vertices collide too (see Collide)
  const Vec3* fixed_target;  // where an attached vertex is this frame (PlaceAttachments)
  BodyView body;
  View sbvh;
  float radius;
  float substeps;  // iterations per frame: substep motion times this is the frame's motion
  int* candidate;  // in: last frame's candidate or -1; out: this frame's
  const int* feature_point;  // per vertex: this frame's driving triangle (FeaturePoints), or -1
  // A backend may run each vertex's query on several threads (OneLane).
  static constexpr bool uses_lanes = true;
  template <class Lanes>
  TRYON_HOT TRYON_HD void operator()(int i, const Lanes& lanes) const {
    const int found = nearest(i, lanes);
    if (lanes.rank() == 0) candidate[i] = found;
  }
  TRYON_HOT TRYON_HD void operator()(int i) const { (*this)(i, OneLane{}); }

  // Where vertex i's query starts: its position and reach, as ContactCandidates
  // reads them now (reach negative: a pinned vertex, which has no candidate).
  struct Start {
    Vec3 p;
    float reach;
  };
  TRYON_HD Start start(int i) const {
    const bool fixed = inv_mass[i] == 0.f;
    if (fixed && attach[i].triangle < 0) return {Vec3{0.f, 0.f, 0.f}, -1.f};  // pinned: placed by the user alone
    // An attached vertex's collision is tested where each substep places it,
    // not where the last collision pushed it (or, in a frame's first stage,
    // where it was last frame): in a crease, the push can bring it nearer to
    // the other side's triangles, which would hide the one it is inside.
    // A limb inside which an attached vertex lies is nearer than the
    // binding's triangle (else the vertex is outside): the search reaches as
    // far as the binding's offset.
    const Vec3 p = fixed ? fixed_target[i] : x[i];
    return {p, radius + (fixed ? fabsf(attach[i].offset) : 1.5f * substeps * length(p - x_prev[i]))};
  }
  // The nearest triangle to s.p within s.reach; `previous`: the vertex's
  // candidate before, or -1.
  template <class Lanes>
  TRYON_HOT TRYON_HD int nearest_from(int i, const Start& s, int previous, const Lanes& lanes) const {
    // The previous candidate bounds the search: the nearest triangle is no
    // farther than it, so the answer is the same and the traversal shorter.
    float r2 = s.reach * s.reach;
    if (previous >= 0) {
      const float previous2 = point_triangle_distance2(body, previous, s.p);
      r2 = feature_point[i] >= 0 ? previous2 : min_f(r2, previous2);
    }
    const Vec3 p = s.p;
    return query_nearest(sbvh, p, r2, [&](int t) { return point_triangle_distance2(body, t, p); }, lanes).prim;
  }

 private:
  template <class Lanes>
  TRYON_HOT TRYON_HD int nearest(int i, const Lanes& lanes) const {
    const int previous = candidate[i];
    const Start s = start(i);
    return s.reach < 0.f ? -1 : nearest_from(i, s, previous, lanes);
  }
};

// A contact refresh started early (SimParams::refresh_lead), in three
// parts. StartRefresh, chained to the last stage of an iteration, keeps
// each vertex's query as ContactCandidates would make it there.
// FinishRefresh answers them while the next iterations run (a GPU runs it
// beside them, on a second stream). TakeRefreshed makes the answers the
// candidates of the last stage of the iteration the refresh is for. The
// query is the same; only its answer arrives some iterations later, which
// the walk from it then covers.
struct alignas(16) RefreshQuery {
  Vec3 p;
  float reach;  // negative: no query (a pinned vertex)
};
static_assert(sizeof(RefreshQuery) == 16, "RefreshQuery: one 16-byte load");

template <class View>
struct StartRefresh {
  ContactCandidates<View> candidates;  // its `substeps`: those left after this iteration
  RefreshQuery* query;
  int* refreshed;  // gets the candidate the query starts from
  TRYON_HOT TRYON_HD void operator()(int i) const {
    const typename ContactCandidates<View>::Start s = candidates.start(i);
    query[i] = RefreshQuery{s.p, s.reach};
    refreshed[i] = candidates.candidate[i];
  }
};

template <class View>
struct FinishRefresh {
  ContactCandidates<View> candidates;
  const RefreshQuery* query;
  int* refreshed;  // in: the candidate the query starts from; out: the refreshed one
  static constexpr bool uses_lanes = true;
  template <class Lanes>
  TRYON_HOT TRYON_HD void operator()(int i, const Lanes& lanes) const {
    const RefreshQuery q = query[i];
    const int previous = refreshed[i];
    const int found = q.reach < 0.f ? -1 : candidates.nearest_from(i, {q.p, q.reach}, previous, lanes);
    if (lanes.rank() == 0) refreshed[i] = found;
  }
  TRYON_HOT TRYON_HD void operator()(int i) const { (*this)(i, OneLane{}); }
};

// Each vertex's refreshed candidate in place of its own: a stage of its
// own, or chained before the solver's end of a substep (TetherCollide or
// JacobiSubstep), which then reads it.
struct TakeRefreshed {
  const int* refreshed;
  int* candidate;
  TRYON_HOT TRYON_HD void operator()(int i) const { candidate[i] = refreshed[i]; }
};

// What the collision's walk (walk_to_nearest) keeps of a step's best
// neighbour while it looks at the others. Both give the same contact.
//  - WalkKeepsCorners: its corners and closest point. Each step's chain of
//    dependent loads stays one triangle deep. This suits the per-element
//    kernels, which those chains bound.
//  - WalkReloadsCorners: its index and distance alone. The winner's corners
//    are loaded again (from L1) and its closest point computed again. That
//    is about twelve fewer live registers, for the batch's fused kernel,
//    which its 64 registers a thread bind (runs 66 to 69 in
//    docs/gpu-fast-path-runs.md).
struct WalkKeepsCorners {
  static constexpr bool reloads = false;
};
struct WalkReloadsCorners {
  static constexpr bool reloads = true;
};

// From triangle t (whose corners are `corners`), the contact of p with the
// triangle nearest to it around t: while the closest point lies on an edge
// or a vertex of t, t walks to a triangle across it that is closer (at most
// 8 steps). Sets t to where the walk ended. Only the winner's normal is
// loaded: a step's contact needs its closest point alone.
template <class Walk = WalkKeepsCorners>
TRYON_INLINE BodyContact walk_to_nearest(const BodyView& body, int& t, TriangleCorners corners, Vec3 p) {
  BodyContact c = triangle_contact(body, t, corners, p);
  for (int step = 0; step < 8; ++step) {
    // Closest to the face interior: this triangle is the local nearest. On
    // an edge or a vertex, the triangles across those edges may be nearer.
    const TriangleFeature f = c.feature;
    if (f == TriangleFeature::face) break;
    const bool across[3] = {f == TriangleFeature::edge_ab || f == TriangleFeature::vertex_a || f == TriangleFeature::vertex_b,
                            f == TriangleFeature::edge_bc || f == TriangleFeature::vertex_b || f == TriangleFeature::vertex_c,
                            f == TriangleFeature::edge_ca || f == TriangleFeature::vertex_c || f == TriangleFeature::vertex_a};
    int next = t;
    float next_d2 = length_squared(p - c.point);
    ClosestPoint next_cp{};                  // WalkKeepsCorners only
    TriangleCorners next_corners = corners;  // the same
    for (int k = 0; k < 3; ++k) {
      const int nb = corners.neighbor(k);
      if (!across[k] || nb < 0) continue;
      const TriangleCorners nb_corners = load_corners(body, nb);
      const ClosestPoint cp = closest_point_on_triangle(p, nb_corners.corner[0].v, nb_corners.corner[1].v,
                                                        nb_corners.corner[2].v);
      const float dn = length_squared(p - cp.point);
      if (dn < next_d2 || (dn == next_d2 && nb < next)) {
        next = nb;
        next_d2 = dn;
        if constexpr (!Walk::reloads) {
          next_cp = cp;
          next_corners = nb_corners;
        }
      }
    }
    if (next == t) break;
    t = next;
    if constexpr (Walk::reloads) {
      corners = load_corners(body, t);
      c = triangle_contact(body, t, corners, p);
    } else {
      c = contact_at(body, t, next_cp, p);
      corners = next_corners;
    }
  }
  return c;
}

// The walk's contact c (on triangle t) where it is outside; where it is
// inside, the contact of the nearest triangle, which t becomes. The walk
// ends on a triangle nearer than its neighbours, not always the nearest:
// its start may be left behind (on a limb's far side) or sit on a body part
// that passes through another. There the sign can be wrong, and a push
// would throw the cloth across the part: on the CesiumMan scene, 4,688 of
// 1.9M walks in 49 frames said inside where the nearest triangle said
// outside, most of them outside every part (winding number 0). Outside is
// the common case, so the query (no farther than the walk's triangle, so a
// short one) seldom runs.
template <class View>
TRYON_INLINE BodyContact confirmed_contact(const BodyView& body, const View& sbvh, int& t, const BodyContact& c,
                                           Vec3 p) {
  if (!(c.distance < 0.f)) return c;
  const BodyContact nearest = body_contact(body, sbvh, p, -c.distance);
  if (nearest.tri < 0 || nearest.tri == t) return c;
  t = nearest.tri;
  return nearest;
}

// A vertex's collision with the body near its candidate triangle.
// - While the closest point lies on an edge or a vertex of the candidate, the
//   candidate walks to a triangle across it that is closer, so it follows the
//   vertex as it slides (a signed distance to a triangle that is no longer the
//   nearest can give the wrong side).
// - Where the walk ends inside the body, the nearest triangle decides
//   (confirmed_contact).
// - Push out to the thickness along the pseudo-normal. The push is not turned
//   into velocity: x_prev moves with it, the inward normal motion is dropped.
// - Static and kinetic friction on the tangential motion of the substep.
// - Attached vertices (kinematic: placed on their body triangle each substep)
//   are pushed out where the binding puts them inside another part of the
//   body (a crease, or a limb passing through the binding), to a quarter of
//   the thickness, with no friction; the next substep places them again.
template <class View>
struct Collide {
  const float* inv_mass;
  const Attachment* attach;
  BodyView body;
  int* candidate;
  float thickness;
  float mu_static;
  float mu_kinetic;
  int* contact;  // per vertex: the body triangle in contact, or -1
  View sbvh;     // the body's S-BVH at this frame (confirmed_contact)

  // What resolve() reads that does not depend on the vertex's position. A
  // stage loads it first (ahead), before its solver's own loads, so that the
  // two chains of dependent loads overlap instead of adding up: a small
  // garment's stage lasts as long as its threads' longest chain.
  struct Ahead {
    int candidate;
    bool attached;              // pinned vertices have no candidate
    TriangleCorners corners{};  // the candidate's, when there is one
  };
  TRYON_HD Ahead ahead(int i) const {
    Ahead a;
    a.candidate = candidate[i];
    a.attached = inv_mass[i] == 0.f;
    if (a.candidate >= 0) a.corners = load_corners(body, a.candidate);
    return a;
  }

  // Vertex i at p (previous position p_prev) after the collision; whether
  // either moved. Sets candidate[i] and contact[i].
  template <class Walk = WalkKeepsCorners>
  TRYON_HOT TRYON_HD bool resolve(int i, Vec3& p, Vec3& p_prev, const Ahead& a) const {
    contact[i] = -1;
    int t = a.candidate;
    if (t < 0) return false;
    const BodyContact c = confirmed_contact(body, sbvh, t, walk_to_nearest<Walk>(body, t, a.corners, p), p);
    candidate[i] = t;
    if (a.attached) {
      const float target = 0.25f * thickness;
      if (!(c.distance < target)) return false;
      p += c.normal * (target - c.distance);
      contact[i] = t;
      return true;
    }
    if (!(c.distance < thickness)) return false;
    const Vec3 n = c.normal;
    const float depth = thickness - c.distance;
    Vec3 v = p - p_prev;
    p += n * depth;
    v -= n * min_f(dot(v, n), 0.f);
    const Vec3 tangent = v - n * dot(v, n);
    const float t_len = length(tangent);
    Vec3 slip{0.f, 0.f, 0.f};
    if (t_len < mu_static * depth)
      slip = -tangent;
    else if (t_len > 0.f)
      slip = tangent * -min_f(mu_kinetic * depth / t_len, 1.f);
    p += slip;
    v += slip;
    p_prev = p - v;
    contact[i] = t;
    return true;
  }
};

// The end of a substep for vertex i, for both solvers: its tether, then its
// collision. The anchor is a fixed vertex, so its position this substep is
// its prediction (Integrate::predicted, which for a fixed vertex reads only
// the pin or the body): the same value Gauss-Seidel's constraints leave at
// the anchor, read without waiting for the anchor's own collision. One stage
// instead of two for Gauss-Seidel, and no order between vertices. Walk: the
// collision's walk (WalkKeepsCorners).
template <class Integrator, class View, class Walk = WalkKeepsCorners>
struct TetherCollide {
  Integrate<Integrator> integrate;  // x, x_prev: the positions Gauss-Seidel's stage updates in place
  const Tether* tethers;            // null: no long-range attachments
  Collide<View> collide;

  // What resolve() reads that does not depend on the vertex's position (see
  // Collide::Ahead).
  struct Ahead {
    Tether tether{-1, 0.f};
    Vec3 anchor{0.f, 0.f, 0.f};  // the anchor's place, when tethered
    typename Collide<View>::Ahead collide;
  };
  TRYON_HD Ahead ahead(int i) const {
    Ahead a;
    if (tethers) a.tether = tethers[i];
    a.collide = collide.ahead(i);
    if (a.tether.anchor >= 0) a.anchor = integrate.fixed_target[a.tether.anchor];  // an anchor is fixed
    return a;
  }
  // Vertex i at p (previous position p_prev), tethered and collided;
  // whether either moved.
  TRYON_HOT TRYON_HD bool resolve(int i, Vec3& p, Vec3& p_prev, const Ahead& a) const {
    bool moved = false;
    if (a.tether.anchor >= 0) {
      p = tethered(p, a.anchor, a.tether.rest);
      moved = true;
    }
    return collide.template resolve<Walk>(i, p, p_prev, a.collide) || moved;
  }
  // Gauss-Seidel's stage, after the constraint colours.
  TRYON_HOT TRYON_HD void operator()(int i) const {
    const Ahead a = ahead(i);
    Vec3 p = integrate.x[i], p_prev = integrate.x_prev[i];
    if (resolve(i, p, p_prev, a)) {
      integrate.x[i] = p;
      integrate.x_prev[i] = p_prev;
    }
  }
};

// The Jacobi solver (SimParams::solver): a substep in two passes.
//  1. JacobiConstraintSteps, per constraint: its step at the predicted
//     positions of its vertices (JacobiPrediction, read only).
//  2. JacobiSubstep, per vertex: its predicted position plus its parts of
//     its constraints' steps, averaged over their strengths and scaled by
//     `relaxation`; then its tether and its collision. It reads only its own
//     vertex's state (a tether's anchor is fixed: its prediction reads
//     neither x nor x_prev), so it writes x and x_prev in place, and then its
//     prediction for the next substep.
// No thread writes another's state, so there are no atomics and no colours:
// two stages a substep, against one a colour for Gauss-Seidel.
//
// Each record that a pass reads at another element's index is 16 bytes,
// aligned: one vector load on a GPU instead of one load a float. Those reads
// are scattered, and a thread's scattered loads, not its arithmetic, are
// what a pass costs.
struct alignas(16) JacobiStep {
  Vec3 move;       // ConstraintStep dir * lambda: the first end moves by move * weight * w
  float strength;  // ConstraintStep::strength
};
static_assert(sizeof(JacobiStep) == 16, "JacobiStep: one 16-byte load");

// A vertex's position after the coming substep's prediction
// (Integrate::predicted) and its inverse mass: what a constraint reads of
// each of its vertices, in one load where Integrate::predicted makes four.
struct alignas(16) JacobiPrediction {
  Vec3 x;
  float inv_mass;
};
static_assert(sizeof(JacobiPrediction) == 16, "JacobiPrediction: one 16-byte load");

// Each vertex's prediction for the first substep of a frame.
template <class Integrator>
struct JacobiPredict {
  Integrate<Integrator> integrate;
  JacobiPrediction* out;
  TRYON_HOT TRYON_HD void operator()(int i) const {
    out[i] = JacobiPrediction{integrate.predicted(i), integrate.inv_mass[i]};
  }
};

template <class Integrator>
struct JacobiConstraintSteps {
  const JacobiPrediction* predicted;  // per vertex: this substep's
  const PackedConstraint* constraints;
  const DistanceConstraint* general;  // PackedConstraint::general_index
  const float* type_stiffness;
  const float* type_compliance;
  float h;
  JacobiStep* steps;  // per constraint
  TRYON_HOT TRYON_HD void operator()(int c) const {
    const PackedConstraint k = constraints[c];
    const float stiffness = type_stiffness[k.type], compliance = type_compliance[k.type];
    ConstraintStep step;
    if (k.is_pair()) {
      const JacobiPrediction a = predicted[k.a], b = predicted[k.b];
      step = ConstraintStep::between<Integrator>(a.x, b.x, a.inv_mass + b.inv_mass, k.rest, stiffness, compliance, h,
                                                 1.f);
    } else {
      const DistanceConstraint g = general[k.general_index()];
      Vec3 q[4] = {};
      float w[4] = {};
      for (int s = 0; s < 4; ++s)
        if (g.v[s] >= 0) {
          const JacobiPrediction v = predicted[g.v[s]];
          q[s] = v.x;
          w[s] = v.inv_mass;
        }
      step = ConstraintStep::of<Integrator>(g, q, w, stiffness, compliance, h, 1.f);
    }
    steps[c] = JacobiStep{step.dir * step.lambda, step.strength};
  }
};

template <class Integrator, class View, class Walk = WalkKeepsCorners>
struct JacobiSubstep {
  // Entries a gather batch (below). On the GPU, 16 independent loads in
  // flight take a grid vertex's 12 entries in one round: in the per-element
  // kernels (run 83) and in the fused ones (runs 90 and 92: the Jacobi batch
  // +0.7 to +0.8 % against 8), though they hold more registers. The CPU's
  // out-of-order cores need no batch, and there the batched loop ran a
  // quarter more instructions in this stage (callgrind). Any size sums the
  // same steps in the same order.
#if defined(__CUDA_ARCH__)
  static constexpr int kGatherBatch = 16;
#else
  static constexpr int kGatherBatch = 1;
#endif
  Integrate<Integrator> integrate;  // x, x_prev: this substep's input, and where its result goes
  const PackedConstraint* constraints;  // in the first pass's order (jacobi_pass_order)
  const DistanceConstraint* general;
  const float* type_stiffness;
  const float* type_compliance;
  JacobiPrediction* predicted;  // per vertex: in, this substep's; out, the next one's
  JacobiStep* steps;            // per constraint (in the first pass's order), from pass 1
  const int* vertex_offsets;    // VertexConstraints: per vertex, num_vertices + 1
  const VertexConstraint* vertex_constraints;  // the constraints on each vertex
  float relaxation;
  TetherCollide<Integrator, View, Walk> finish;  // its positions are not used: the anchors are fixed vertices

  // Each vertex's prediction for the first substep of a frame.
  TRYON_HD JacobiPredict<Integrator> first_predictions() const {
    return JacobiPredict<Integrator>{integrate, predicted};
  }
  // Pass 1 of a substep.
  TRYON_HD JacobiConstraintSteps<Integrator> constraint_steps() const {
    return JacobiConstraintSteps<Integrator>{predicted,       constraints, general,   type_stiffness,
                                             type_compliance, integrate.h, steps};
  }

  TRYON_HOT TRYON_HD void operator()(int i) const {
    const JacobiPrediction own = predicted[i];
    // Loaded before the steps, so that their loads overlap (Collide::Ahead).
    const typename TetherCollide<Integrator, View, Walk>::Ahead ahead = finish.ahead(i);
    const Vec3 x_before = integrate.x[i];
    const float wi = own.inv_mass;
    Vec3 p = own.x;
    if (wi > 0.f) {
      Vec3 sum{0.f, 0.f, 0.f};
      float strength = 0.f;
      // kGatherBatch entries at a time: first all their loads, then all
      // their steps' (each load of a batch waits for no other), then the
      // sums in the entries' order. A vertex of a grid has 12 entries (4
      // stretch, 4 shear, 4 bend): at 16 a batch one round of two loads,
      // at 8 two rounds.
      const int begin = vertex_offsets[i], end = vertex_offsets[i + 1];
      for (int e0 = begin; e0 < end; e0 += kGatherBatch) {
        VertexConstraint entry[kGatherBatch] = {};
        JacobiStep step[kGatherBatch] = {};
        for (int k = 0; k < kGatherBatch; ++k)
          if (e0 + k < end) entry[k] = vertex_constraints[e0 + k];
        for (int k = 0; k < kGatherBatch; ++k)
          if (e0 + k < end) step[k] = steps[entry[k].constraint];
        for (int k = 0; k < kGatherBatch; ++k)
          if (e0 + k < end) {
            sum += step[k].move * (entry[k].factor * wi);
            strength += step[k].strength;
          }
      }
      // Averaging keeps a vertex pulled by many stiff constraints from
      // overshooting; weak ones (bending) dilute the stiff ones little.
      p += sum * (relaxation / max_f(strength, 1.f));
    }
    Vec3 p_prev = wi == 0.f ? p : x_before;
    finish.resolve(i, p, p_prev, ahead);  // fixed vertices have no tether
    integrate.x[i] = p;
    integrate.x_prev[i] = p_prev;
    // What Integrate::predicted gives at the next substep from the x and
    // x_prev just written (a fixed vertex's place holds for the frame). Its
    // choice is written out here on values in registers: a helper shared
    // with predicted() changed the code of the fused kernels (PTX), which
    // no GPU run has measured.
    predicted[i] = JacobiPrediction{
        wi == 0.f ? integrate.fixed_target[i]
                  : Integrator::predict(p, p_prev, integrate.gravity, integrate.h, integrate.velocity_keep),
        wi};
  }
};

// ---------------------------------------------------------------- face collisions
// Optional (SimParams::face_collisions). Collide keeps each cloth vertex out
// of the body, but a thin or sharp part of it (a hand, an elbow) can come up
// between the vertices and thread the cloth, which it then drags. Where it
// does, points between the vertices are inside: FaceCollide keeps each
// cloth triangle's centroid and each edge's midpoint (build_face_samples)
// out too. Per sample, it walks from the nearest of its vertices' contact
// candidates to the triangle nearest the point (a BVH query only where the
// walk ends inside: confirmed_contact) and stores the push that would take
// it out to the thickness; FaceGather then moves each vertex by the mean of
// its samples' pushes, before the stage of the vertices' own collisions.
// Per sample, then per vertex: no atomics, deterministic. Two stages of their own, so that the solvers' stages (and
// the fused kernels' registers) stay as they are with the option off.
// (Here, below the Jacobi solver, whose predictions they read.)

// The per-sample half.
template <class View>
struct FaceCollide {
  const Vec3* x;                      // positions (Gauss-Seidel)
  const JacobiPrediction* predicted;  // or, when set, the Jacobi predictions
  const float* inv_mass;
  const Tri* samples;    // build_face_samples: 3 vertices, or 2 and -1
  const int* candidate;  // per cloth vertex (ContactCandidates, Collide)
  BodyView body;
  View sbvh;  // the body's S-BVH at this frame (confirmed_contact)
  float thickness;
  Vec3* push;  // per sample: the push of each of its vertices, or zero
  TRYON_HD Vec3 position(int v) const { return predicted ? predicted[v].x : x[v]; }
  TRYON_HOT TRYON_HD void operator()(int s) const {
    const Tri f = samples[s];
    const int n = f.c < 0 ? 2 : 3;
    const int vertex[3] = {f.a, f.b, f.c};
    Vec3 d{0.f, 0.f, 0.f};
    bool free = false;
    Vec3 c{0.f, 0.f, 0.f};
    for (int k = 0; k < n; ++k) {
      free = free || inv_mass[vertex[k]] > 0.f;
      c += position(vertex[k]);
    }
    if (free) {
      c = c * (1.f / static_cast<float>(n));
      // The nearest of the vertices' candidates (the lower index on a tie),
      // then on to the nearest triangle around it: the sign of a distance
      // to a triangle that is not the nearest can be wrong (Collide). Where
      // the walk ends inside, the nearest triangle decides.
      int t = -1;
      float t_d2 = FLT_MAX;
      for (int k = 0; k < n; ++k) {
        const int tk = candidate[vertex[k]];
        if (tk < 0 || tk == t) continue;
        const float d2 = point_triangle_distance2(body, tk, c);
        if (d2 < t_d2 || (d2 == t_d2 && tk < t)) {
          t = tk;
          t_d2 = d2;
        }
      }
      if (t >= 0) {
        const BodyContact walked = walk_to_nearest(body, t, load_corners(body, t), c);
        const BodyContact nearest = confirmed_contact(body, sbvh, t, walked, c);
        // With equal weights, a push of the sample moves each of its
        // vertices by the whole push (the position-based step for a point
        // of weights b_k moves vertex k by b_k / sum(b^2) of it).
        if (nearest.distance < thickness) d = nearest.normal * (thickness - nearest.distance);
      }
    }
    push[s] = d;
  }
};

// The per-vertex half: a free vertex moves by the mean of the pushes of its
// samples that push it, and so does its previous position (Gauss-Seidel:
// x_prev; Jacobi: x, which its substep takes as the previous position), so
// that the push adds no velocity. Jacobi's prediction moves with it.
struct FaceGather {
  Vec3* x;
  Vec3* x_prev;                 // null with Jacobi
  JacobiPrediction* predicted;  // set with Jacobi
  const float* inv_mass;
  const int* offsets;  // per vertex, num_vertices + 1, into samples
  const int* samples;  // each vertex's samples (build_face_samples)
  const Vec3* push;    // per sample (FaceCollide)
  TRYON_HOT TRYON_HD void operator()(int i) const {
    if (inv_mass[i] == 0.f) return;
    Vec3 sum{0.f, 0.f, 0.f};
    int pushing = 0;
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
      const Vec3 d = push[samples[k]];
      if (d.x != 0.f || d.y != 0.f || d.z != 0.f) {
        sum += d;
        ++pushing;
      }
    }
    if (pushing == 0) return;
    const Vec3 d = sum * (1.f / static_cast<float>(pushing));
    x[i] += d;
    if (predicted)
      predicted[i].x += d;
    else
      x_prev[i] += d;
  }
};

// ---------------------------------------------------------------- metrics
template <class View>
struct SignedDistances {
  const Vec3* x;
  BodyView body;
  View sbvh;
  float* out;
  TRYON_HD void operator()(int i) const { out[i] = body_contact(body, sbvh, x[i], FLT_MAX).distance; }
};

// |l - l0| / l0 of each mesh edge (stretch and shear constraints; others: -1).
struct ConstraintStrain {
  const Vec3* x;
  const PackedConstraint* constraints;
  float* out;
  TRYON_HD void operator()(int c) const {
    const PackedConstraint k = constraints[c];
    if ((k.type != kStretch && k.type != kShear) || !k.is_pair() || !(k.rest > 0.f)) {
      out[c] = -1.f;
      return;
    }
    out[c] = fabsf(length(x[k.a] - x[k.b]) - k.rest) / k.rest;
  }
};

// The distance between the two ends of each constraint.
struct ConstraintGap {
  const Vec3* x;
  const PackedConstraint* constraints;
  const DistanceConstraint* general;
  float* out;
  TRYON_HD void operator()(int c) const {
    const PackedConstraint k = constraints[c];
    if (k.is_pair()) {
      out[c] = length(x[k.a] - x[k.b]);
      return;
    }
    const DistanceConstraint g = general[k.general_index()];
    Vec3 e0{0.f, 0.f, 0.f}, e1{0.f, 0.f, 0.f};
    for (int s = 0; s < 4; ++s)
      if (g.v[s] >= 0) {
        if (s < 2) e0 += x[g.v[s]] * g.weight[s]; else e1 += x[g.v[s]] * g.weight[s];
      }
    out[c] = length(e0 - e1);
  }
};

}  // namespace tryon
