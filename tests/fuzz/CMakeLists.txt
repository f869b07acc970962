# libFuzzer targets (clang only): configure a separate build with
#   CXX=clang++ cmake -S . -B build-fuzz -DTRYON_FUZZ=ON
# scripts/fuzz.sh does that and runs each target on its seed corpus.
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
foreach(target fuzz_obj fuzz_ply fuzz_gltf fuzz_scene)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${target} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_compile_options(${target} PRIVATE ${fuzz_flags})
  target_link_options(${target} PRIVATE ${fuzz_flags})
endforeach()
