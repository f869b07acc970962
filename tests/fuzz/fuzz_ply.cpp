// Fuzzes the PLY reader (ASCII and binary) and validation of its mesh.
#include "fuzz_common.hpp"
#include "tryon/cloth/model.hpp"
#include "tryon/io/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_one(data, size, [](const std::string& in) {
    const tryon::TriMesh m = tryon::io::parse_ply(in, "fuzz.ply");
    tryon::validate_mesh(m.vertices, m.triangles, "fuzz.ply");
  });
}
