// Loads a glTF written by tryon-drape and checks its shape: usage
// check_gltf FILE.glb FRAMES CLOTH_VERTICES BODY_VERTICES. Exits 1 on a mismatch.
#include <tiny_gltf.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: check_gltf FILE.glb FRAMES CLOTH_VERTICES BODY_VERTICES\n");
    return 2;
  }
  const std::size_t frames = std::strtoul(argv[2], nullptr, 10);
  const std::size_t verts[2] = {std::strtoul(argv[3], nullptr, 10), std::strtoul(argv[4], nullptr, 10)};
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&m, &err, &warn, argv[1])) {
    std::fprintf(stderr, "check_gltf: %s: %s\n", argv[1], err.c_str());
    return 1;
  }
  bool ok = m.meshes.size() == 2 && m.animations.size() == 1 && m.animations[0].channels.size() == 2;
  for (std::size_t k = 0; ok && k < 2; ++k) {
    const tinygltf::Primitive& p = m.meshes[k].primitives.at(0);
    ok = m.accessors[p.attributes.at("POSITION")].count == verts[k] && p.targets.size() == frames - 1 &&
         m.meshes[k].weights.size() == frames - 1;
  }
  std::printf("check_gltf: %s: %zu meshes, %zu animations: %s\n", argv[1], m.meshes.size(), m.animations.size(),
              ok ? "as expected" : "MISMATCH");
  return ok ? 0 : 1;
}
