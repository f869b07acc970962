// Fuzzes the OBJ path: tinyobjloader, the triangulation, the checks, and
// validation of the resulting mesh.
#define TINYOBJLOADER_IMPLEMENTATION
#include "fuzz_common.hpp"
#include "tryon/io/obj.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_one(data, size, [](const std::string& in) {
    const tryon::TriMesh m = tryon::io::parse_obj(in, "fuzz.obj");
    tryon::validate_mesh(m.vertices, m.triangles, "fuzz.obj");
    tryon::io::read_stitches_from_text(in, "fuzz.obj", static_cast<int>(m.vertices.size()));
  });
}
