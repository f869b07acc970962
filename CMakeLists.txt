cmake_minimum_required(VERSION 3.24)
project(tryon VERSION 0.1.0 LANGUAGES CXX)

set(TRYON_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO (where nvcc is found), ON or OFF")
set_property(CACHE TRYON_CUDA PROPERTY STRINGS AUTO ON OFF)
set(TRYON_CUDA_ARCHITECTURES 90 CACHE STRING "CUDA architectures of the CUDA backend")
option(TRYON_BUILD_TESTS "Build the tests" ON)
option(TRYON_BUILD_BENCH "Build the benchmarks" ON)
option(TRYON_BUILD_EXAMPLES "Build the examples and the tryon-drape command" ON)
option(TRYON_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz.sh)" OFF)
option(TRYON_BENCH_EMBREE "Compare the CPU LBVH build with Embree's in the benchmarks" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenMP REQUIRED)

# --- tryon::tryon: the headers and the CPU backend
add_library(tryon INTERFACE)
add_library(tryon::tryon ALIAS tryon)
target_include_directories(tryon INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/backends/cpu/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tryon INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_features(tryon INTERFACE cxx_std_17)

# --- tryon::io: mesh and scene files (OBJ, PLY, glTF, JSON scenes), headers in
# include/tryon/io. Optional: built where tinyobjloader, TinyGLTF and
# nlohmann_json are found (Debian: libtinyobjloader-dev, libtinygltf-dev,
# nlohmann-json3-dev).
find_package(tinyobjloader CONFIG QUIET)
find_package(TinyGLTF CONFIG QUIET)
find_package(nlohmann_json 3 CONFIG QUIET)
set(TRYON_HAVE_IO OFF)
if(tinyobjloader_FOUND AND TinyGLTF_FOUND AND nlohmann_json_FOUND)
  set(TRYON_HAVE_IO ON)
  add_library(tryon_io INTERFACE)
  add_library(tryon::io ALIAS tryon_io)
  set_target_properties(tryon_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(tryon_io INTERFACE tryon::tryon tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF
                        nlohmann_json::nlohmann_json)
endif()
message(STATUS "tryon: file I/O (tryon::io) ${TRYON_HAVE_IO}")

# --- tryon::cuda: the CUDA backend, compiled, for any C++ compiler
set(TRYON_HAVE_CUDA OFF)
if(NOT TRYON_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(TRYON_HAVE_CUDA ON)
  elseif(TRYON_CUDA STREQUAL "ON")
    message(FATAL_ERROR "TRYON_CUDA=ON but no CUDA compiler was found (is nvcc on PATH?)")
  endif()
endif()
if(TRYON_HAVE_CUDA)
  set(CMAKE_CUDA_ARCHITECTURES ${TRYON_CUDA_ARCHITECTURES})
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  add_subdirectory(backends/cuda)
endif()
message(STATUS "tryon: CUDA backend ${TRYON_HAVE_CUDA}")

if(TRYON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRYON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT TRYON_HAVE_IO)
    message(FATAL_ERROR "TRYON_FUZZ needs clang++ (CXX=clang++) and tryon::io's dependencies")
  endif()
  add_subdirectory(tests/fuzz)
endif()
if(TRYON_BUILD_EXAMPLES)
  if(NOT TRYON_HAVE_IO)
    message(FATAL_ERROR "The examples need tryon::io: install libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev "
                        "(scripts/setup.sh), or configure with -DTRYON_BUILD_EXAMPLES=OFF")
  endif()
  add_subdirectory(examples)
endif()
if(TRYON_BUILD_BENCH)
  if(NOT TRYON_HAVE_IO OR NOT TARGET tryon_scene_data)
    message(FATAL_ERROR "The benchmarks read the shipped scenes: they need tryon::io and the examples "
                        "(scripts/setup.sh), or configure with -DTRYON_BUILD_BENCH=OFF")
  endif()
  add_subdirectory(bench)
endif()

# --- install and export: find_package(tryon CONFIG)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ backends/cpu/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tryon EXPORT tryonTargets)
if(TRYON_HAVE_IO)
  install(TARGETS tryon_io EXPORT tryonIoTargets)
  install(EXPORT tryonIoTargets NAMESPACE tryon:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tryon)
endif()
install(EXPORT tryonTargets NAMESPACE tryon:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tryon)
configure_package_config_file(cmake/tryonConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tryonConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tryon)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tryonConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tryonConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tryonConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tryon)
