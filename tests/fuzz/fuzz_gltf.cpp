// Fuzzes the glTF body path: tinygltf's parser, the accessors, the skin and
// the animation, then evaluating the pose and validating the mesh.
#include <fstream>  // tiny_gltf.h's implementation needs it first
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include "fuzz_common.hpp"
#include "tryon/cloth/model.hpp"
#include "tryon/io/gltf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_one(data, size, [](const std::string& in) {
    const tryon::io::GltfBody body = tryon::io::GltfBody::parse(in, "fuzz.gltf");
    tryon::validate_skin(body.skin, "fuzz.gltf");
    const std::vector<tryon::Vec3> v = body.vertices_at(0.5 * body.duration);
    tryon::validate_mesh(v, body.triangles, "fuzz.gltf");
  });
}
