// Fuzzes the scene-file parser.
#include "fuzz_common.hpp"
#include "tryon/io/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzz_one(data, size, [](const std::string& in) { tryon::io::parse_scene(in, "fuzz.json", "/data"); });
}
