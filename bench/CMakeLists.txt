find_package(benchmark REQUIRED CONFIG)

add_executable(bench_lbvh bench_lbvh.cpp)
target_link_libraries(bench_lbvh PRIVATE tryon::tryon benchmark::benchmark)
if(TRYON_BENCH_EMBREE)
  find_package(embree 3 CONFIG QUIET)
  if(embree_FOUND)
    target_compile_definitions(bench_lbvh PRIVATE TRYON_BENCH_EMBREE)
    target_link_libraries(bench_lbvh PRIVATE embree)
  else()
    message(STATUS "tryon: Embree 3 not found; bench_lbvh runs without the side-by-side builder")
  endif()
endif()

add_executable(bench_frame bench_frame.cpp)
target_link_libraries(bench_frame PRIVATE tryon::tryon tryon::io benchmark::benchmark)
target_compile_definitions(bench_frame PRIVATE TRYON_BENCH_DATA="${CMAKE_BINARY_DIR}/data"
                                               TRYON_BENCH_SCENES="${PROJECT_SOURCE_DIR}/examples/scenes")
add_dependencies(bench_frame tryon_scene_data)

if(TRYON_HAVE_CUDA)
  add_executable(bench_cuda bench_cuda.cpp)
  target_link_libraries(bench_cuda PRIVATE tryon::cuda tryon::io benchmark::benchmark)
  target_compile_definitions(bench_cuda PRIVATE TRYON_BENCH_DATA="${CMAKE_BINARY_DIR}/data"
                                                TRYON_BENCH_SCENES="${PROJECT_SOURCE_DIR}/examples/scenes")
  add_dependencies(bench_cuda tryon_scene_data)
endif()
