// Mesh files by extension (.obj, .ply) and body sequences: per-frame meshes
// with a fixed topology.
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/io/obj.hpp"
#include "tryon/io/ply.hpp"

namespace tryon::io {

inline std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Reads an OBJ or PLY file; `triangulated` receives the number of polygons
// split into triangles.
inline TriMesh read_mesh(const std::string& path, int* triangulated = nullptr) {
  const std::string e = lower_extension(path);
  if (e == ".obj") return read_obj(path, triangulated);
  if (e == ".ply") return read_ply(path, triangulated);
  throw InputError(path + ": unknown mesh format '" + e + "' (known: .obj, .ply)");
}

inline void write_mesh(const std::string& path, const std::vector<Vec3>& v, const std::vector<Tri>& t) {
  const std::string e = lower_extension(path);
  if (e == ".obj") return write_obj(path, v, t);
  if (e == ".ply") return write_ply(path, v, t);
  throw InputError(path + ": unknown mesh format '" + e + "' (known: .obj, .ply)");
}

// The frames of a body sequence, in order. `source` is either a folder, whose
// .obj or .ply files (one kind only) are taken, or a pattern with one `*` in
// the file name (`frames/shell*.obj`). Files are ordered by the number at the
// end of their stem (shell2 before shell10), then by name.
inline std::vector<std::string> sequence_files(const std::string& source) {
  namespace fs = std::filesystem;
  fs::path folder = source;
  std::string prefix, suffix;
  bool pattern = false;
  const std::string name = fs::path(source).filename().string();
  const std::size_t star = name.find('*');
  if (star != std::string::npos) {
    pattern = true;
    folder = fs::path(source).parent_path();
    if (folder.empty()) folder = ".";
    prefix = name.substr(0, star);
    suffix = name.substr(star + 1);
    if (suffix.find('*') != std::string::npos) throw InputError(source + ": a pattern may hold one '*' only");
  }
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": not a folder");
  std::vector<std::pair<long, std::string>> files;
  std::string kind;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string file = e.path().filename().string();
    const std::string ext = lower_extension(file);
    if (pattern) {
      if (file.size() < prefix.size() + suffix.size() || file.compare(0, prefix.size(), prefix) != 0 ||
          file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
        continue;
    } else if (ext != ".obj" && ext != ".ply") {
      continue;
    }
    if (kind.empty()) kind = ext;
    if (ext != kind)
      throw InputError(source + ": the sequence mixes " + kind + " and " + ext + " files");
    const std::string stem = e.path().stem().string();
    std::size_t d = stem.size();
    while (d > 0 && std::isdigit(static_cast<unsigned char>(stem[d - 1]))) --d;
    const long k = d < stem.size() && stem.size() - d < 10 ? std::stol(stem.substr(d)) : -1;
    files.push_back({k, e.path().string()});
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> out;
  for (const auto& f : files) out.push_back(f.second);
  if (out.empty()) throw InputError(source + ": no .obj or .ply frames");
  return out;
}

// Reads frame `path` of a sequence and checks that it has the topology of
// frame 0 (`first`): the same vertex count and the same triangles.
inline TriMesh read_sequence_frame(const std::string& path, const TriMesh& first) {
  TriMesh m = read_mesh(path);
  if (m.vertices.size() != first.vertices.size() || m.triangles.size() != first.triangles.size())
    throw InputError(path + ": the body has " + std::to_string(m.vertices.size()) + " vertices and " +
                     std::to_string(m.triangles.size()) + " triangles, frame 0 has " +
                     std::to_string(first.vertices.size()) + " and " + std::to_string(first.triangles.size()));
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Tri &a = m.triangles[t], &b = first.triangles[t];
    if (a.a != b.a || a.b != b.b || a.c != b.c)
      throw InputError(path + ": triangle " + std::to_string(t) + " differs from frame 0 (the topology must be fixed)");
  }
  return m;
}

}  // namespace tryon::io
