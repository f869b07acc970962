find_package(Catch2 REQUIRED CONFIG)
include(Catch)

add_library(tryon_test_main OBJECT test_main.cpp)
target_link_libraries(tryon_test_main PUBLIC Catch2::Catch2)

function(tryon_add_test name label)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:tryon_test_main>)
  target_link_libraries(${name} PRIVATE tryon::tryon Catch2::Catch2)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  catch_discover_tests(${name} PROPERTIES LABELS ${label})
endfunction()

tryon_add_test(test_geometry cpu test_geometry.cpp)
tryon_add_test(test_lbvh_cpu cpu test_lbvh_cpu.cpp)
tryon_add_test(test_simulator_cpu cpu test_simulator_cpu.cpp)
if(TRYON_HAVE_IO)
  tryon_add_test(test_io cpu test_io.cpp)
  target_link_libraries(test_io PRIVATE tryon::io)
  target_compile_definitions(test_io PRIVATE TRYON_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                             TRYON_CESIUM_GLTF="${PROJECT_SOURCE_DIR}/data/cesiumman/CesiumMan.gltf")
endif()

if(TRYON_HAVE_CUDA)
  # Built with the host C++ compiler against the prebuilt tryon::cuda, as a
  # g++ user would; runs only where a GPU is present (label cuda).
  tryon_add_test(test_cuda cuda test_cuda.cpp)
  target_link_libraries(test_cuda PRIVATE tryon::cuda)
  # The backend's own primitives (graphs, streams), compiled by nvcc.
  add_executable(test_cuda_backend test_cuda_backend.cu $<TARGET_OBJECTS:tryon_test_main>)
  set_target_properties(test_cuda_backend PROPERTIES CUDA_ARCHITECTURES "${TRYON_CUDA_ARCHITECTURES}")
  target_include_directories(test_cuda_backend PRIVATE ${PROJECT_SOURCE_DIR}/backends/cuda/include)
  target_link_libraries(test_cuda_backend PRIVATE tryon::tryon Catch2::Catch2 CUDA::cudart_static)
  target_compile_options(test_cuda_backend PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall>)
  catch_discover_tests(test_cuda_backend PROPERTIES LABELS cuda)
  # The no-device path on every machine: CUDA_VISIBLE_DEVICES=-1 hides the
  # GPUs from the CUDA runtime, so this runs (label cpu) with or without one.
  add_executable(test_cuda_no_device test_cuda_no_device.cpp $<TARGET_OBJECTS:tryon_test_main>)
  target_link_libraries(test_cuda_no_device PRIVATE tryon::tryon tryon::cuda Catch2::Catch2)
  target_compile_options(test_cuda_no_device PRIVATE -Wall -Wextra)
  catch_discover_tests(test_cuda_no_device PROPERTIES LABELS cpu ENVIRONMENT CUDA_VISIBLE_DEVICES=-1)
endif()

# A downstream project finds the installed package and builds with g++ alone.
add_test(NAME downstream_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream -DEXPECT_IO=${TRYON_HAVE_IO} -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)
set_tests_properties(downstream_package PROPERTIES LABELS cpu)
