// Host-side cooking of a garment and a body: constraints from the topology,
// masses from areas, the adjacency that per-element gathers read.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/geometry.hpp"

namespace tryon {

// Stretch: mesh edges. Shear: the mesh edges that are the diagonal of a quad
// (its two triangles are right-angled opposite it, as in a triangulated quad
// mesh). Bend: the two vertices opposite each interior edge. Seam: stitches.
enum ConstraintType : int { kStretch = 0, kBend = 1, kSeam = 2, kShear = 3, kConstraintTypes = 4 };

// A distance constraint between two ends; each end is a weighted sum of up to
// two vertices (-1 unused). Edges and bends use one vertex an end; a stitch
// joins a vertex to a point on an edge.
struct DistanceConstraint {
  int v[4];
  float weight[4];
  float rest;
  int type;
};

// The solvers' copy of a constraint: 16 bytes, one load on a GPU, where a
// DistanceConstraint is 40 (the solvers read every constraint each
// substep). Edges and bends (one vertex an end, weight 1) hold their two
// vertices; the others (stitches) hold a = -1 - their index in a list of
// general constraints, b = -1.
struct alignas(16) PackedConstraint {  // aligned: one 16-byte load
  int a, b;
  float rest;
  int type;
  TRYON_HD bool is_pair() const { return a >= 0; }
  TRYON_HD int general_index() const { return -1 - a; }
};

static_assert(sizeof(PackedConstraint) == 16, "PackedConstraint: one 16-byte load");

// What a Gauss-Seidel projection of constraint c reads besides its record
// and the positions, kept at c: a pair's inverse masses (zero for a general
// constraint, whose vertices' masses are read at its slots) and its type's
// stiffness and compliance. Read at c beside the record, they wait on no
// other load, where read at the record's vertices and type they wait on
// the record: a colour's projection waits on one level of loads, not two.
struct alignas(16) ColourWeights {
  float wa, wb;  // inverse masses of PackedConstraint::a and ::b
  float stiffness, compliance;
};
static_assert(sizeof(ColourWeights) == 16, "ColourWeights: one 16-byte load");

// packed[c]'s ColourWeights, from the garment's inverse masses and the
// stiffness and compliance of each ConstraintType.
inline std::vector<ColourWeights> colour_weights(const std::vector<PackedConstraint>& packed,
                                                 const std::vector<float>& inv_mass,
                                                 const std::vector<float>& type_stiffness,
                                                 const std::vector<float>& type_compliance) {
  std::vector<ColourWeights> out;
  out.reserve(packed.size());
  for (const PackedConstraint& k : packed) {
    const std::size_t type = static_cast<std::size_t>(k.type);
    out.push_back(ColourWeights{k.is_pair() ? inv_mass.at(static_cast<std::size_t>(k.a)) : 0.f,
                                k.is_pair() ? inv_mass.at(static_cast<std::size_t>(k.b)) : 0.f,
                                type_stiffness.at(type), type_compliance.at(type)});
  }
  return out;
}

struct PackedConstraints {
  std::vector<PackedConstraint> packed;      // in the order of the input
  std::vector<DistanceConstraint> general;   // the ones that are not pairs
};

inline PackedConstraints pack_constraints(const std::vector<DistanceConstraint>& constraints) {
  PackedConstraints out;
  out.packed.reserve(constraints.size());
  for (const DistanceConstraint& k : constraints) {
    const bool pair = k.v[0] >= 0 && k.v[2] >= 0 && k.v[1] < 0 && k.v[3] < 0 && k.weight[0] == 1.f && k.weight[2] == 1.f;
    if (pair) {
      out.packed.push_back(PackedConstraint{k.v[0], k.v[2], k.rest, k.type});
    } else {
      out.packed.push_back(PackedConstraint{-1 - static_cast<int>(out.general.size()), -1, k.rest, k.type});
      out.general.push_back(k);
    }
  }
  return out;
}

// Stitch a to the point (1-ratio)*b + ratio*c of edge (b, c), at zero length.
struct Stitch {
  int a, b, c;
  float ratio;
};

// A garment vertex bound to a body triangle: it sits at the barycentric point
// (u, v, w) plus `offset` along the triangle's normal, at every body pose.
struct Attachment {
  int vertex;
  int triangle;
  float u, v, w;
  float offset;
};

struct ClothTopology {
  // Sorted by colour: no two constraints of one colour share a vertex, so a
  // colour is projected in parallel and the colours in sequence (coloured
  // Gauss-Seidel, deterministic on every backend).
  std::vector<DistanceConstraint> constraints;
  std::vector<int> colour_offsets;  // colour c is constraints [offsets[c], offsets[c+1])
  std::vector<float> inv_mass;
  int count(ConstraintType t) const {
    return static_cast<int>(std::count_if(constraints.begin(), constraints.end(),
                                          [t](const DistanceConstraint& c) { return c.type == t; }));
  }
};

// Greedy colouring in constraint order, stretch first: each constraint takes
// the lowest colour that none of its vertices has yet. Then a stable sort by
// colour. The same input always gives the same colouring.
inline void colour_constraints(ClothTopology& topo, int num_vertices) {
  // Bit c % 64 of used[v * words + c / 64]: colour c touches vertex v. One
  // word a vertex holds 64 colours; a constraint that needs more adds one.
  int words = 1;
  std::vector<std::uint64_t> used(static_cast<std::size_t>(num_vertices), 0);
  std::vector<int> colour(topo.constraints.size());
  int colours = 0;
  for (std::size_t ci = 0; ci < topo.constraints.size(); ++ci) {
    const DistanceConstraint& k = topo.constraints[ci];
    int c = -1;
    for (int w = 0; w < words && c < 0; ++w) {
      std::uint64_t taken = 0;
      for (int s = 0; s < 4; ++s)
        if (k.v[s] >= 0) taken |= used[static_cast<std::size_t>(k.v[s]) * words + w];
      if (~taken != 0) {
        c = 64 * w;
        while ((taken >> (c % 64)) & 1) ++c;
      }
    }
    if (c < 0) {  // every colour so far touches one of its vertices
      c = 64 * words;
      std::vector<std::uint64_t> wider(static_cast<std::size_t>(num_vertices) * (words + 1), 0);
      for (int v = 0; v < num_vertices; ++v)
        std::copy_n(used.begin() + static_cast<std::ptrdiff_t>(v) * words, words,
                    wider.begin() + static_cast<std::ptrdiff_t>(v) * (words + 1));
      used.swap(wider);
      ++words;
    }
    for (int s = 0; s < 4; ++s)
      if (k.v[s] >= 0) used[static_cast<std::size_t>(k.v[s]) * words + c / 64] |= std::uint64_t{1} << (c % 64);
    colour[ci] = c;
    colours = std::max(colours, c + 1);
  }
  // A stable counting sort by colour.
  topo.colour_offsets.assign(static_cast<std::size_t>(colours) + 1, 0);
  for (int c : colour) ++topo.colour_offsets[static_cast<std::size_t>(c) + 1];
  for (int c = 0; c < colours; ++c) topo.colour_offsets[c + 1] += topo.colour_offsets[c];
  std::vector<int> next(topo.colour_offsets.begin(), topo.colour_offsets.end() - 1);
  std::vector<DistanceConstraint> sorted(topo.constraints.size());
  for (std::size_t ci = 0; ci < topo.constraints.size(); ++ci)
    sorted[static_cast<std::size_t>(next[colour[ci]]++)] = topo.constraints[ci];
  topo.constraints.swap(sorted);
}

inline std::string vertex_name(int i) { return "vertex " + std::to_string(i); }

// What validate_mesh accepts but reports: a caller may warn about these.
struct MeshReport {
  int zero_area_triangles = 0;  // allowed: they get no normal and no mass share
  int non_manifold_edges = 0;   // edges of more than two triangles; allowed
  int first_zero_area = -1, first_non_manifold_triangle = -1;
  // Pairs of triangles that pass through each other (find_crossings): cloth
  // caught between two such surfaces of a body cannot be outside both, so
  // some of it is measured inside.
  int crossing_pairs = 0;
  int first_crossing[2] = {-1, -1};
  std::string warnings(const std::string& what) const {
    std::string w;
    if (crossing_pairs)
      w += what + ": " + std::to_string(crossing_pairs) + " pairs of triangles pass through each other (first: " +
           std::to_string(first_crossing[0]) + " and " + std::to_string(first_crossing[1]) +
           "); cloth caught between them can end inside\n";
    if (zero_area_triangles)
      w += what + ": " + std::to_string(zero_area_triangles) + " zero-area triangles (first: triangle " +
           std::to_string(first_zero_area) + ")\n";
    if (non_manifold_edges)
      w += what + ": " + std::to_string(non_manifold_edges) + " non-manifold edges (first in triangle " +
           std::to_string(first_non_manifold_triangle) + ")\n";
    return w;
  }
};

// Checks a triangle mesh: non-empty, finite coordinates, indices in range and
// distinct within a triangle; these throw InputError. Zero-area triangles and
// non-manifold edges are allowed and counted in the report. `what` names the
// mesh in the message.
inline MeshReport validate_mesh(const std::vector<Vec3>& v, const std::vector<Tri>& f, const std::string& what) {
  if (v.empty()) throw InputError(what + ": the mesh has no vertices");
  if (f.empty()) throw InputError(what + ": the mesh has no triangles");
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!is_finite(v[i])) throw InputError(what + ": " + vertex_name(static_cast<int>(i)) + " is NaN or Inf");
  const int n = static_cast<int>(v.size());
  MeshReport report;
  std::vector<std::pair<std::uint64_t, int>> edges;  // (sorted vertex pair, triangle)
  edges.reserve(3 * f.size());
  for (std::size_t t = 0; t < f.size(); ++t) {
    const Tri& tri = f[t];
    for (int k : {tri.a, tri.b, tri.c})
      if (k < 0 || k >= n)
        throw InputError(what + ": triangle " + std::to_string(t) + " has index " + std::to_string(k) +
                         " out of range [0, " + std::to_string(n) + ")");
    if (tri.a == tri.b || tri.b == tri.c || tri.a == tri.c)
      throw InputError(what + ": triangle " + std::to_string(t) + " repeats a vertex index");
    if (!(length_squared(cross(v[tri.b] - v[tri.a], v[tri.c] - v[tri.a])) > 0.f)) {
      if (report.zero_area_triangles++ == 0) report.first_zero_area = static_cast<int>(t);
    }
    const int c[3] = {tri.a, tri.b, tri.c};
    for (int e = 0; e < 3; ++e) {
      const std::uint64_t lo = static_cast<std::uint64_t>(std::min(c[e], c[(e + 1) % 3]));
      const std::uint64_t hi = static_cast<std::uint64_t>(std::max(c[e], c[(e + 1) % 3]));
      edges.push_back({lo << 32 | hi, static_cast<int>(t)});
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i > 2 && report.non_manifold_edges++ == 0) report.first_non_manifold_triangle = edges[i].second;
    i = j;
  }
  return report;
}

namespace mesh_detail {
// Whether segment pq crosses triangle abc: its ends strictly on either side
// of the plane, the crossing point within the triangle.
inline bool segment_crosses(Vec3 p, Vec3 q, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = cross(b - a, c - a);
  const float dp = dot(p - a, n), dq = dot(q - a, n);
  if (!((dp > 0.f && dq < 0.f) || (dp < 0.f && dq > 0.f))) return false;
  const Vec3 x = p + (q - p) * (dp / (dp - dq));
  return dot(cross(b - a, x - a), n) >= 0.f && dot(cross(c - b, x - b), n) >= 0.f &&
         dot(cross(a - c, x - c), n) >= 0.f;
}
}  // namespace mesh_detail

// The pairs of triangles of a checked mesh (validate_mesh) that pass through
// each other, an edge of one crossing the other: a report of those alone.
// Triangles with a corner at the same position are skipped: neighbours, also
// across a texture seam where a vertex is split into copies. A sweep along x
// over the triangles' boxes; not run by the simulator (a batch would pay it
// for every pair), but by tryon-drape on the body's first pose.
inline MeshReport find_crossings(const std::vector<Vec3>& v, const std::vector<Tri>& f) {
  MeshReport report;
  std::vector<Aabb> box(f.size());
  std::vector<int> order(f.size());
  for (std::size_t t = 0; t < f.size(); ++t) {
    box[t] = triangle_aabb(v[f[t].a], v[f[t].b], v[f[t].c]);
    order[t] = static_cast<int>(t);
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) { return box[a].lo.x < box[b].lo.x; });
  auto edges_cross = [&](const Tri& s, const Tri& t) {
    const int e[3][2] = {{s.a, s.b}, {s.b, s.c}, {s.c, s.a}};
    for (const auto& ends : e)
      if (mesh_detail::segment_crosses(v[ends[0]], v[ends[1]], v[t.a], v[t.b], v[t.c])) return true;
    return false;
  };
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int a = order[i];
    for (std::size_t j = i + 1; j < order.size() && box[order[j]].lo.x <= box[a].hi.x; ++j) {
      const int b = order[j];
      if (!overlaps(box[a], box[b])) continue;
      const Tri &ta = f[a], &tb = f[b];
      bool neighbours = false;
      for (int p : {ta.a, ta.b, ta.c})
        for (int q : {tb.a, tb.b, tb.c}) neighbours = neighbours || v[p] == v[q];
      if (neighbours || !(edges_cross(ta, tb) || edges_cross(tb, ta))) continue;
      // The first pair by index, whatever the sweep's order.
      const int lo = std::min(a, b), hi = std::max(a, b);
      int* first = report.first_crossing;
      if (report.crossing_pairs++ == 0 || lo < first[0] || (lo == first[0] && hi < first[1])) {
        first[0] = lo;
        first[1] = hi;
      }
    }
  }
  return report;
}

// Builds the constraints of a garment whose rest shape is `rest`. Masses come
// from triangle areas times `density`; `fixed` vertices (pins, attachments)
// get zero inverse mass.
inline ClothTopology build_cloth_topology(const std::vector<Vec3>& rest, const std::vector<Tri>& tris,
                                          const std::vector<Stitch>& stitches, float density,
                                          const std::vector<char>& fixed) {
  const int n = static_cast<int>(rest.size());
  ClothTopology topo;
  // Masses: a third of each adjacent triangle's area.
  std::vector<double> mass(n, 0.0);
  double total_area = 0.0;
  for (const Tri& t : tris) {
    const double area = 0.5 * length(cross(rest[t.b] - rest[t.a], rest[t.c] - rest[t.a]));
    total_area += area;
    for (int k : {t.a, t.b, t.c}) mass[k] += area * density / 3.0;
  }
  // Vertices of only degenerate triangles still need a finite mass.
  const double floor_mass = std::max(1e-9, 1e-3 * total_area * density / std::max(1, n));
  topo.inv_mass.resize(n);
  for (int i = 0; i < n; ++i)
    topo.inv_mass[i] = fixed.size() > static_cast<std::size_t>(i) && fixed[i] ? 0.f
                                                                                : static_cast<float>(1.0 / std::max(mass[i], floor_mass));

  auto add = [&](int a, int b, int type) {
    DistanceConstraint c{{a, -1, b, -1}, {1.f, 0.f, 1.f, 0.f}, length(rest[a] - rest[b]), type};
    topo.constraints.push_back(c);
  };
  // Edges, with the vertex opposite each side, to find interior edges.
  std::map<std::pair<int, int>, std::vector<int>> opposite;
  for (const Tri& t : tris) {
    const int v[3] = {t.a, t.b, t.c};
    for (int k = 0; k < 3; ++k) {
      const int a = v[k], b = v[(k + 1) % 3], o = v[(k + 2) % 3];
      opposite[{std::min(a, b), std::max(a, b)}].push_back(o);
    }
  }
  // The angle at vertex o of triangle (a, b, o), in the rest shape.
  auto angle_at = [&](int o, int a, int b) { return corner_angle(rest[o], rest[a], rest[b]); };
  const float right = 1.5707963f, tolerance = 0.35f;  // 20 degrees
  for (const auto& e : opposite) {
    const int a = e.first.first, b = e.first.second;
    bool diagonal = e.second.size() == 2 && e.second[0] != e.second[1];
    for (std::size_t k = 0; diagonal && k < e.second.size(); ++k)
      diagonal = std::fabs(angle_at(e.second[k], a, b) - right) < tolerance;
    add(a, b, diagonal ? kShear : kStretch);
  }
  for (const auto& e : opposite)
    if (e.second.size() == 2 && e.second[0] != e.second[1]) add(e.second[0], e.second[1], kBend);
  for (std::size_t s = 0; s < stitches.size(); ++s) {
    const Stitch& st = stitches[s];
    for (int k : {st.a, st.b, st.c})
      if (k < 0 || k >= n) throw InputError("tryon: stitch " + std::to_string(s) + " names vertex " +
                                            std::to_string(k) + " out of range");
    if (!(st.ratio >= 0.f && st.ratio <= 1.f))
      throw InputError("tryon: stitch " + std::to_string(s) + " has ratio outside [0, 1]");
    topo.constraints.push_back({{st.a, -1, st.b, st.c}, {1.f, 0.f, 1.f - st.ratio, st.ratio}, 0.f, kSeam});
  }
  colour_constraints(topo, n);
  return topo;
}

// The constraints on each vertex, for the Jacobi solver's per-vertex gather:
// CSR over the vertices, in constraint order (so the sum over them has a
// fixed order), with the vertex's signed weight in each (+ on the first
// end, - on the second).
struct alignas(8) VertexConstraint {  // aligned: one 8-byte load
  int constraint;  // constraint index
  float factor;    // +-weight of the vertex in that constraint
};
static_assert(sizeof(VertexConstraint) == 8, "VertexConstraint: one 8-byte load");

struct VertexConstraints {
  std::vector<int> offsets;                  // num_vertices + 1
  std::vector<VertexConstraint> constraints;
};
// `slot_of[c]`: where the solver keeps constraint c's step (its place in
// jacobi_pass_order); the entries stay in the order of c.
inline VertexConstraints build_vertex_constraints(const std::vector<DistanceConstraint>& constraints, int num_vertices,
                                                  const std::vector<int>& slot_of) {
  // Up to 4 entries a constraint, counted in int offsets: refuse, not wrap.
  constexpr std::size_t kMaxConstraints = static_cast<std::size_t>(INT32_MAX) / 4;
  if (constraints.size() > kMaxConstraints)
    throw InputError("garment: " + std::to_string(constraints.size()) +
                     " constraints are more than the Jacobi solver indexes (" + std::to_string(kMaxConstraints) + ")");
  VertexConstraints vc;
  vc.offsets.assign(num_vertices + 1, 0);
  for (const DistanceConstraint& k : constraints)
    for (int s = 0; s < 4; ++s)
      if (k.v[s] >= 0) ++vc.offsets[k.v[s] + 1];
  for (int i = 0; i < num_vertices; ++i) vc.offsets[i + 1] += vc.offsets[i];
  vc.constraints.resize(vc.offsets[num_vertices]);
  std::vector<int> fill(vc.offsets.begin(), vc.offsets.end() - 1);
  for (std::size_t c = 0; c < constraints.size(); ++c)
    for (int s = 0; s < 4; ++s) {
      const int v = constraints[c].v[s];
      if (v < 0) continue;
      vc.constraints[fill[v]++] =
          VertexConstraint{slot_of[c], (s < 2 ? 1.f : -1.f) * constraints[c].weight[s]};
    }
  return vc;
}

// The order in which the Jacobi solver's first pass takes the constraints:
// by their lowest vertex (ties: in their order), so that a GPU warp's
// constraints share vertices and read neighbouring ones. The colour order,
// which Gauss-Seidel needs, spreads each colour's few constraints over the
// whole garment. Returns the constraint indices in that order.
inline std::vector<int> jacobi_pass_order(const std::vector<DistanceConstraint>& constraints) {
  std::vector<int> lowest(constraints.size());
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    int v = INT32_MAX;
    for (int s = 0; s < 4; ++s)
      if (constraints[c].v[s] >= 0) v = std::min(v, constraints[c].v[s]);
    lowest[c] = v;
  }
  std::vector<int> order(constraints.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return lowest[a] < lowest[b]; });
  return order;
}

// What the Jacobi solver reads of the constraints: the constraints in the
// first pass's `order` (a permutation of their indices; the simulator's is
// jacobi_pass_order), and each vertex's entries, which point at the steps'
// places in that order but stay in the constraints' own order.
struct JacobiTables {
  PackedConstraints pass;
  VertexConstraints vertices;
};
inline JacobiTables build_jacobi_tables(const std::vector<DistanceConstraint>& constraints, int num_vertices,
                                        const std::vector<int>& order) {
  if (order.size() != constraints.size())
    throw InputError("tryon: the Jacobi pass order has " + std::to_string(order.size()) + " entries for " +
                     std::to_string(constraints.size()) + " constraints");
  std::vector<DistanceConstraint> in_order(order.size());
  std::vector<int> slot_of(order.size(), -1);
  for (std::size_t j = 0; j < order.size(); ++j) {
    const int c = order[j];
    if (c < 0 || c >= static_cast<int>(order.size()) || slot_of[c] >= 0)
      throw InputError("tryon: the Jacobi pass order is not a permutation (entry " + std::to_string(j) + ")");
    in_order[j] = constraints[c];
    slot_of[c] = static_cast<int>(j);
  }
  return JacobiTables{pack_constraints(in_order), build_vertex_constraints(constraints, num_vertices, slot_of)};
}

// The points of the cloth that the face collisions keep out of the body
// (FaceCollide), besides its vertices: each triangle's centroid and each
// edge's midpoint, as the vertices they are the mean of (an edge's third is
// -1), triangles first, then the edges in order of their first triangle.
// With each vertex's samples (FaceGather), in sample order.
struct FaceSamples {
  std::vector<Tri> samples;
  std::vector<int> offsets;  // num_vertices + 1, into vertex_samples
  std::vector<int> vertex_samples;
};
inline FaceSamples build_face_samples(const std::vector<Tri>& tris, int num_vertices) {
  FaceSamples fs;
  fs.samples = tris;
  std::vector<std::pair<int, int>> seen;  // edges (low, high) so far
  for (const Tri& t : tris)
    for (const std::pair<int, int>& e : {std::pair<int, int>{t.a, t.b}, {t.b, t.c}, {t.c, t.a}})
      seen.push_back({std::min(e.first, e.second), std::max(e.first, e.second)});
  // First occurrence of each edge, in the order met.
  std::vector<std::size_t> order(seen.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return seen[x] < seen[y]; });
  std::vector<char> first(seen.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k)
    if (k == 0 || seen[order[k]] != seen[order[k - 1]]) first[order[k]] = 1;
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (first[k]) fs.samples.push_back(Tri{seen[k].first, seen[k].second, -1});
  fs.offsets.assign(num_vertices + 1, 0);
  for (const Tri& s : fs.samples)
    for (int v : {s.a, s.b, s.c})
      if (v >= 0) ++fs.offsets[v + 1];
  for (int i = 0; i < num_vertices; ++i) fs.offsets[i + 1] += fs.offsets[i];
  fs.vertex_samples.resize(fs.offsets[num_vertices]);
  std::vector<int> fill(fs.offsets.begin(), fs.offsets.end() - 1);
  for (std::size_t k = 0; k < fs.samples.size(); ++k)
    for (int v : {fs.samples[k].a, fs.samples[k].b, fs.samples[k].c})
      if (v >= 0) fs.vertex_samples[fill[v]++] = static_cast<int>(k);
  return fs;
}

// A long-range attachment (Kim, Chentanez and Mueller 2012): a free vertex
// may be no farther from its anchor (the nearest pinned or attached vertex
// along the fabric) than the rest path length between them.
struct Tether {
  int anchor;  // -1: none
  float rest;
};

// For each free vertex, the nearest fixed vertex along the fabric and the
// distance to it: a multi-source Dijkstra over the rest shape's edges and the
// stitches. Paths over edges are never shorter than the geodesic, so a tether
// never resists a deformation that keeps the fabric's lengths. (Straight 2-ring
// chords, which shorten the zig-zag, were tried: on the Rumba scene the tighter
// tethers pulled more cloth into the body, 116 vertices inside against 47.)
inline std::vector<Tether> build_tethers(const std::vector<Vec3>& rest, const std::vector<Tri>& tris,
                                         const std::vector<Stitch>& stitches, const std::vector<char>& fixed) {
  const int n = static_cast<int>(rest.size());
  std::vector<std::vector<std::pair<int, float>>> adj(n);
  auto link = [&](int a, int b, float w) {
    adj[a].push_back({b, w});
    adj[b].push_back({a, w});
  };
  for (const Tri& t : tris) {
    const int v[3] = {t.a, t.b, t.c};
    for (int k = 0; k < 3; ++k) link(v[k], v[(k + 1) % 3], length(rest[v[k]] - rest[v[(k + 1) % 3]]));
  }
  for (const Stitch& st : stitches) {
    const Vec3 q = rest[st.b] * (1.f - st.ratio) + rest[st.c] * st.ratio;
    link(st.a, st.b, length(rest[st.a] - q) + length(q - rest[st.b]));
    link(st.a, st.c, length(rest[st.a] - q) + length(q - rest[st.c]));
  }
  std::vector<Tether> out(n, Tether{-1, 0.f});
  std::vector<double> dist(n, 1e300);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int i = 0; i < n; ++i)
    if (i < static_cast<int>(fixed.size()) && fixed[i]) {
      dist[i] = 0.0;
      out[i].anchor = i;
      queue.push({0.0, i});
    }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [u, w] : adj[v]) {
      const double nd = d + w;
      // Ties go to the lower anchor index, so the result does not depend on the queue.
      if (nd < dist[u] || (nd == dist[u] && out[v].anchor < out[u].anchor)) {
        dist[u] = nd;
        out[u].anchor = out[v].anchor;
        queue.push({nd, u});
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    if (i < static_cast<int>(fixed.size()) && fixed[i]) out[i] = Tether{-1, 0.f};
    else if (out[i].anchor >= 0) out[i].rest = static_cast<float>(dist[i]);
  }
  return out;
}

// The body's fixed topology: the triangle across each edge (for the edge
// pseudo-normals) and the triangles around each vertex (for vertex normals).
struct BodyTopology {
  std::vector<Tri> tris;
  std::vector<int> edge_neighbor;  // 3 per triangle: across ab, bc, ca; -1 on a border
  std::vector<int> vertex_offsets;  // CSR, nv+1
  std::vector<int> vertex_corners;  // 3*triangle + corner
  int num_vertices = 0;
};

inline BodyTopology build_body_topology(int num_vertices, const std::vector<Tri>& tris) {
  BodyTopology b;
  b.tris = tris;
  b.num_vertices = num_vertices;
  const int m = static_cast<int>(tris.size());
  b.edge_neighbor.assign(3 * static_cast<std::size_t>(m), -1);
  std::map<std::pair<int, int>, std::vector<int>> edge_tris;  // edge -> 3*tri + edge slot
  for (int t = 0; t < m; ++t) {
    const int v[3] = {tris[t].a, tris[t].b, tris[t].c};
    for (int k = 0; k < 3; ++k) {
      const int a = v[k], c = v[(k + 1) % 3];
      edge_tris[{std::min(a, c), std::max(a, c)}].push_back(3 * t + k);
    }
  }
  // Non-manifold edges (more than two triangles) keep -1: their pseudo-normal
  // falls back to the triangle's own normal.
  for (const auto& e : edge_tris)
    if (e.second.size() == 2) {
      b.edge_neighbor[e.second[0]] = e.second[1] / 3;
      b.edge_neighbor[e.second[1]] = e.second[0] / 3;
    }
  b.vertex_offsets.assign(num_vertices + 1, 0);
  for (const Tri& t : tris)
    for (int k : {t.a, t.b, t.c}) ++b.vertex_offsets[k + 1];
  for (int i = 0; i < num_vertices; ++i) b.vertex_offsets[i + 1] += b.vertex_offsets[i];
  b.vertex_corners.resize(b.vertex_offsets[num_vertices]);
  std::vector<int> fill(b.vertex_offsets.begin(), b.vertex_offsets.end() - 1);
  for (int t = 0; t < m; ++t) {
    const int v[3] = {tris[t].a, tris[t].b, tris[t].c};
    for (int k = 0; k < 3; ++k) b.vertex_corners[fill[v[k]]++] = 3 * t + k;
  }
  return b;
}

}  // namespace tryon
