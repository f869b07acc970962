// PLY reading: ASCII, binary little- and big-endian. Debian packages no PLY
// library, so this reader is small and strict: the `vertex` element's x, y, z
// (any scalar type) and the `face` element's index list; other elements and
// properties are skipped. Polygons are fan-triangulated, and the count of
// those is returned, so a caller can say so.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tryon/error.hpp"
#include "tryon/procedural.hpp"

namespace tryon::io {

namespace ply_detail {

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

// Size in bytes of a PLY scalar type name, 0 if unknown.
inline int scalar_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct Property {
  std::string name, type;
  bool is_list = false;
  std::string count_type;  // lists: the type of the length
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

// Reads scalars from the body of the file, in its format, with bounds checks.
class Reader {
 public:
  Reader(const std::string& path, const std::string& data, std::size_t pos, Format f)
      : path_(path), data_(data), pos_(pos), format_(f) {}

  double scalar(const std::string& type) {
    if (format_ == Format::kAscii) return ascii_number();
    const int size = scalar_size(type);
    if (pos_ + size > data_.size()) fail("the file ends inside the data");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, size);
    pos_ += size;
    const bool little = format_ == Format::kBinaryLittle;
    std::uint64_t u = 0;
    for (int i = 0; i < size; ++i) u |= static_cast<std::uint64_t>(b[little ? i : size - 1 - i]) << (8 * i);
    if (type == "float" || type == "float32") {
      const std::uint32_t w = static_cast<std::uint32_t>(u);
      float v;
      std::memcpy(&v, &w, 4);
      return v;
    }
    if (type == "double" || type == "float64") {
      double v;
      std::memcpy(&v, &u, 8);
      return v;
    }
    const bool is_signed = type[0] != 'u';
    if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1u) u |= ~std::uint64_t{0} << (8 * size);  // sign-extend
    return is_signed ? static_cast<double>(static_cast<std::int64_t>(u)) : static_cast<double>(u);
  }

  // Bytes left, to bound counts taken from the header.
  std::size_t remaining() const { return data_.size() - pos_; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

 private:
  double ascii_number() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) fail("the file ends inside the data");
    const char* start = data_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(start, &end);
    if (end == start) fail("a number was expected at byte " + std::to_string(pos_));
    pos_ += static_cast<std::size_t>(end - start);
    return v;
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  Format format_;
};

}  // namespace ply_detail

// Parses PLY text or bytes already in memory; `path` names it in errors.
// `triangulated` (if given) receives the number of polygons with more than
// three corners that were split into triangles.
inline TriMesh parse_ply(const std::string& data, const std::string& path, int* triangulated = nullptr) {
  using namespace ply_detail;
  auto fail = [&](const std::string& what) -> void { throw InputError(path + ": " + what); };
  if (data.compare(0, 3, "ply") != 0) fail("not a PLY file (it does not start with 'ply')");
  const std::size_t header_end = data.find("end_header");
  if (header_end == std::string::npos) fail("the PLY header has no end_header line");
  std::size_t body = data.find('\n', header_end);
  if (body == std::string::npos) body = data.size(); else ++body;
  std::istringstream header(data.substr(0, header_end));
  std::string line;
  Format format = Format::kAscii;
  bool have_format = false;
  std::vector<Element> elements;
  for (int number = 1; std::getline(header, line); ++number) {
    std::istringstream in(line);
    std::string word;
    in >> word;
    const std::string where = "header line " + std::to_string(number) + ": ";
    if (word == "format") {
      std::string f;
      in >> f;
      if (f == "ascii") format = Format::kAscii;
      else if (f == "binary_little_endian") format = Format::kBinaryLittle;
      else if (f == "binary_big_endian") format = Format::kBinaryBig;
      else fail(where + "unknown format '" + f + "'");
      have_format = true;
    } else if (word == "element") {
      Element e;
      long long count = -1;
      if (!(in >> e.name >> count) || count < 0) fail(where + "malformed element line");
      e.count = static_cast<std::uint64_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail(where + "a property before any element");
      Property p;
      in >> p.type;
      if (p.type == "list") {
        p.is_list = true;
        in >> p.count_type >> p.type;
        if (scalar_size(p.count_type) == 0 || p.count_type.find("float") != std::string::npos ||
            p.count_type == "double")
          fail(where + "list length type '" + p.count_type + "' is not an integer type");
      }
      if (scalar_size(p.type) == 0) fail(where + "unknown property type '" + p.type + "'");
      if (!(in >> p.name)) fail(where + "property without a name");
      elements.back().properties.push_back(p);
    } else if (word != "ply" && word != "comment" && word != "obj_info" && !word.empty()) {
      fail(where + "unexpected '" + word + "'");
    }
  }
  if (!have_format) fail("the PLY header has no format line");

  TriMesh m;
  int split = 0;
  Reader r(path, data, body, format);
  bool have_vertices = false;
  for (const Element& e : elements) {
    // Every entry takes at least one byte (binary) or one character (ASCII)
    // per property: a count beyond that is a lie of the header.
    if (!e.properties.empty() && e.count > r.remaining() / e.properties.size() + 1)
      fail("element '" + e.name + "' claims " + std::to_string(e.count) + " entries, more than the file holds");
    int ix = -1, iy = -1, iz = -1, ilist = -1;
    for (int p = 0; p < static_cast<int>(e.properties.size()); ++p) {
      const Property& q = e.properties[p];
      if (e.name == "vertex" && !q.is_list) {
        if (q.name == "x") ix = p;
        if (q.name == "y") iy = p;
        if (q.name == "z") iz = p;
      }
      if (e.name == "face" && q.is_list && (q.name == "vertex_indices" || q.name == "vertex_index")) ilist = p;
    }
    if (e.name == "vertex") {
      if (ix < 0 || iy < 0 || iz < 0) fail("the vertex element lacks x, y or z");
      have_vertices = true;
      m.vertices.reserve(e.count);
    }
    if (e.name == "face" && ilist < 0) fail("the face element has no vertex_indices list");
    if (e.properties.empty()) continue;  // no data to read, whatever the count claims
    std::vector<double> values(e.properties.size());
    std::vector<long long> poly;
    for (std::uint64_t k = 0; k < e.count; ++k) {
      poly.clear();
      for (int p = 0; p < static_cast<int>(e.properties.size()); ++p) {
        const Property& q = e.properties[p];
        if (!q.is_list) {
          values[p] = r.scalar(q.type);
          continue;
        }
        const double n = r.scalar(q.count_type);
        if (!(n >= 0 && n <= 1e6) || n != std::floor(n))
          fail(e.name + " " + std::to_string(k) + ": bad list length " + std::to_string(n));
        for (int i = 0; i < static_cast<int>(n); ++i) {
          const double v = r.scalar(q.type);
          if (p == ilist) {
            if (v != std::floor(v) || !(std::fabs(v) < 2e9))
              fail("face " + std::to_string(k) + ": index " + std::to_string(v) + " is not an integer");
            poly.push_back(static_cast<long long>(v));
          }
        }
      }
      if (e.name == "vertex")
        m.vertices.push_back({static_cast<float>(values[ix]), static_cast<float>(values[iy]),
                              static_cast<float>(values[iz])});
      if (e.name == "face") {
        if (poly.size() < 3) fail("face " + std::to_string(k) + " has " + std::to_string(poly.size()) + " corners");
        if (poly.size() > 3) ++split;
        for (std::size_t i = 0; i < poly.size(); ++i)
          if (poly[i] < 0 || poly[i] >= static_cast<long long>(m.vertices.size()))
            fail("face " + std::to_string(k) + " refers to vertex " + std::to_string(poly[i]) + " but the file has " +
                 std::to_string(m.vertices.size()) + (have_vertices ? "" : " (no vertex element before the faces)"));
        for (std::size_t i = 1; i + 1 < poly.size(); ++i)
          m.triangles.push_back({static_cast<int>(poly[0]), static_cast<int>(poly[i]), static_cast<int>(poly[i + 1])});
      }
    }
  }
  if (m.vertices.empty()) fail("the PLY has no vertices");
  if (m.triangles.empty()) fail("the PLY has no faces");
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (!is_finite(m.vertices[i])) fail("vertex " + std::to_string(i) + " is NaN or Inf");
  if (triangulated) *triangulated = split;
  return m;
}

inline TriMesh read_ply(const std::string& path, int* triangulated = nullptr) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": no such file");
  const std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return parse_ply(data, path, triangulated);
}

// Writes a binary little-endian PLY (on a little-endian host).
inline void write_ply(const std::string& path, const std::vector<Vec3>& v, const std::vector<Tri>& t) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write");
  f << "ply\nformat binary_little_endian 1.0\ncomment written by tryon\nelement vertex " << v.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << t.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(Vec3)));
  for (const Tri& tri : t) {
    const unsigned char three = 3;
    f.write(reinterpret_cast<const char*>(&three), 1);
    f.write(reinterpret_cast<const char*>(&tri), sizeof(Tri));
  }
  if (!f) throw Error(path + ": write failed");
}

}  // namespace tryon::io
