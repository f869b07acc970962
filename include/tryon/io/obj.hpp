// OBJ reading (through tinyobjloader) and writing for the drape command.
#pragma once

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tryon/cloth/model.hpp"
#include "tryon/error.hpp"
#include "tryon/procedural.hpp"

namespace tryon::io {

// Parses OBJ text already in memory; `path` names it in errors. Polygons are
// fan-triangulated; `triangulated` (if given) receives how many there were.
inline TriMesh parse_obj(const std::string& text, const std::string& path, int* triangulated = nullptr) {
  // `vw` lines (skin weights, unused here) are commented out first:
  // tinyobjloader 2.0 converts their joint ids to int without a range check,
  // which is undefined behaviour on a hostile file (found by fuzz_obj).
  std::string clean;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i > 0 && text[i - 1] != '\n' && text[i - 1] != '\r') continue;
    std::size_t k = i;
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t')) ++k;
    if (text.compare(k, 2, "vw") == 0) {
      if (clean.empty()) clean = text;
      clean[k] = '#';
    }
  }
  if (!clean.empty()) return parse_obj(clean, path, triangulated);
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // done below, so that the polygons are counted
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(text, "", config))
    throw InputError(path + ": not a readable OBJ file: " + reader.Error());
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  TriMesh m;
  const std::size_t nv = attrib.vertices.size() / 3;
  m.vertices.resize(nv);
  for (std::size_t i = 0; i < nv; ++i)
    m.vertices[i] = {attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]};
  int split = 0;
  std::size_t face = 0;
  for (const auto& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    std::size_t first = 0;
    for (const unsigned corners : shape.mesh.num_face_vertices) {
      if (first + corners > idx.size()) throw InputError(path + ": face " + std::to_string(face) + " is truncated");
      for (std::size_t c = 0; c < corners; ++c) {
        const int k = idx[first + c].vertex_index;
        if (k < 0 || static_cast<std::size_t>(k) >= nv)
          throw InputError(path + ": face " + std::to_string(face) + " refers to vertex " + std::to_string(k + 1) +
                           " but the file has " + std::to_string(nv));
      }
      if (corners < 3) throw InputError(path + ": face " + std::to_string(face) + " has fewer than 3 corners");
      if (corners > 3) ++split;
      for (std::size_t c = 1; c + 1 < corners; ++c)
        m.triangles.push_back({idx[first].vertex_index, idx[first + c].vertex_index, idx[first + c + 1].vertex_index});
      first += corners;
      ++face;
    }
  }
  if (m.vertices.empty()) throw InputError(path + ": the OBJ has no vertices");
  if (m.triangles.empty()) throw InputError(path + ": the OBJ has no faces");
  for (std::size_t i = 0; i < nv; ++i)
    if (!is_finite(m.vertices[i])) throw InputError(path + ": vertex " + std::to_string(i + 1) + " is NaN or Inf");
  if (triangulated) *triangulated = split;
  return m;
}

// Reads the triangles of an OBJ file. Errors name the file and what is wrong.
inline TriMesh read_obj(const std::string& path, int* triangulated = nullptr) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": no such file");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return parse_obj(text, path, triangulated);
}

// Keeps the first `count` vertices and the triangles that use only them.
inline TriMesh take_vertices(const TriMesh& m, int count) {
  TriMesh out;
  out.vertices.assign(m.vertices.begin(), m.vertices.begin() + std::min<std::size_t>(count, m.vertices.size()));
  for (const Tri& t : m.triangles)
    if (t.a < count && t.b < count && t.c < count) out.triangles.push_back(t);
  return out;
}

// Merges vertices closer than `tolerance` (the seams of unwelded panels) and
// drops triangles that collapse. Returns the number of vertices merged away.
inline int weld(TriMesh& m, float tolerance) {
  if (!(tolerance > 0.f)) return 0;
  const float cell = tolerance;
  std::map<std::tuple<long, long, long>, std::vector<int>> grid;
  std::vector<int> rep(m.vertices.size());
  auto key = [&](Vec3 p, int dx, int dy, int dz) {
    return std::make_tuple(static_cast<long>(std::floor(p.x / cell)) + dx, static_cast<long>(std::floor(p.y / cell)) + dy,
                           static_cast<long>(std::floor(p.z / cell)) + dz);
  };
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3 p = m.vertices[i];
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(key(p, dx, dy, dz));
          if (it == grid.end()) continue;
          for (int j : it->second)
            if (length(m.vertices[j] - p) <= tolerance) {
              found = j;
              break;
            }
        }
    rep[i] = found >= 0 ? found : static_cast<int>(i);
    if (found < 0) grid[key(p, 0, 0, 0)].push_back(static_cast<int>(i));
  }
  std::vector<int> new_index(m.vertices.size(), -1);
  std::vector<Vec3> verts;
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (rep[i] == static_cast<int>(i)) {
      new_index[i] = static_cast<int>(verts.size());
      verts.push_back(m.vertices[i]);
    }
  std::vector<Tri> tris;
  for (const Tri& t : m.triangles) {
    const Tri r{new_index[rep[t.a]], new_index[rep[t.b]], new_index[rep[t.c]]};
    if (r.a != r.b && r.b != r.c && r.a != r.c) tris.push_back(r);
  }
  const int merged = static_cast<int>(m.vertices.size() - verts.size());
  m.vertices.swap(verts);
  m.triangles.swap(tris);
  return merged;
}

// Reads the sewing lines `stitch a b c ratio` of OBJ text (Codim-IPC's
// convention: 0-based vertex indices): vertex a is sewn to the point
// (1-ratio)*b + ratio*c. Other lines are ignored; `path` names it in errors.
inline std::vector<Stitch> read_stitches_from_text(const std::string& text, const std::string& path,
                                                   int num_vertices) {
  std::istringstream f(text);
  std::vector<Stitch> out;
  std::string line;
  for (int number = 1; std::getline(f, line); ++number) {
    if (line.rfind("stitch", 0) != 0) continue;
    std::istringstream in(line.substr(6));
    Stitch s{};
    if (!(in >> s.a >> s.b >> s.c >> s.ratio))
      throw InputError(path + ":" + std::to_string(number) + ": malformed stitch line (want: stitch a b c ratio)");
    for (int k : {s.a, s.b, s.c})
      if (k < 0 || k >= num_vertices)
        throw InputError(path + ":" + std::to_string(number) + ": stitch vertex " + std::to_string(k) +
                         " out of range [0, " + std::to_string(num_vertices) + ")");
    if (!(s.ratio >= 0.f && s.ratio <= 1.f))
      throw InputError(path + ":" + std::to_string(number) + ": stitch ratio outside [0, 1]");
    out.push_back(s);
  }
  if (out.empty()) throw InputError(path + ": no stitch lines");
  return out;
}

inline std::vector<Stitch> read_stitches(const std::string& path, int num_vertices) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": no such file");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return read_stitches_from_text(text, path, num_vertices);
}

inline void write_obj(const std::string& path, const std::vector<Vec3>& v, const std::vector<Tri>& t) {
  std::ofstream f(path);
  if (!f) throw Error(path + ": cannot write");
  f.setf(std::ios::fixed);
  f.precision(6);
  for (const Vec3& p : v) f << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const Tri& tri : t) f << "f " << tri.a + 1 << ' ' << tri.b + 1 << ' ' << tri.c + 1 << '\n';
  if (!f) throw Error(path + ": write failed");
}

}  // namespace tryon::io
