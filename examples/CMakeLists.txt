add_executable(example_drape_sphere drape_sphere.cpp)
target_link_libraries(example_drape_sphere PRIVATE tryon::tryon)

find_package(tinyobjloader CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
# PNG previews need OSMesa and stb (Debian: libosmesa6-dev, libstb-dev); without
# them tryon-drape builds without --png-frames, and says so when asked.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(STB IMPORTED_TARGET stb)
add_executable(tryon-drape tryon_drape.cpp)
target_include_directories(tryon-drape PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tryon-drape PRIVATE tryon::tryon tinyobjloader::tinyobjloader CLI11::CLI11 TinyGLTF::TinyGLTF)
if(OSMESA_FOUND AND STB_FOUND)
  target_compile_definitions(tryon-drape PRIVATE TRYON_HAVE_OSMESA)
  target_link_libraries(tryon-drape PRIVATE PkgConfig::OSMESA PkgConfig::STB)
else()
  message(STATUS "tryon: OSMesa or stb not found; tryon-drape is built without PNG previews")
endif()
if(TRYON_HAVE_CUDA)
  target_compile_definitions(tryon-drape PRIVATE TRYON_HAVE_CUDA)
  target_link_libraries(tryon-drape PRIVATE tryon::cuda)
endif()

# The shipped scene, unpacked into the build tree for the command and the tests.
set(TRYON_SCENE_DIR ${CMAKE_BINARY_DIR}/data CACHE INTERNAL "")
add_custom_command(OUTPUT ${TRYON_SCENE_DIR}/rumba/shell0.obj ${TRYON_SCENE_DIR}/dress_knife_drape.obj
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/data/cipc -DDEST=${TRYON_SCENE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/unpack_scene.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/data/cipc/Rumba_Dancing.tar.xz ${PROJECT_SOURCE_DIR}/data/cipc/dress_knife_drape.obj.xz
  COMMENT "Unpacking the Rumba scene")
add_custom_target(tryon_scene_data ALL DEPENDS ${TRYON_SCENE_DIR}/rumba/shell0.obj)
add_dependencies(tryon-drape tryon_scene_data)

if(TRYON_BUILD_TESTS)
  set(drape $<TARGET_FILE:tryon-drape>)
  set(scene --body-sequence ${TRYON_SCENE_DIR}/rumba --garment ${TRYON_SCENE_DIR}/dress_knife_drape.obj
            --garment-vertices 15656 --garment-offset 0,0.75,0 --stitches ${TRYON_SCENE_DIR}/dress_knife_stage.obj
            --weld 0 --attach-within 0.003 --attach-above 1.1 --backend cpu)
  # The shipped scene, first 11 frames: the parts of the quality bar that hold
  # today (see README: the strain bar of 2 % mean and 10 % max is not met yet,
  # so this guards the present 5 % mean against regressions).
  add_test(NAME drape_rumba_first_frames
    COMMAND ${drape} ${scene} --frames 11 --out ${CMAKE_CURRENT_BINARY_DIR}/test-out
            --metrics-csv ${CMAKE_CURRENT_BINARY_DIR}/test-out/metrics.csv
            --check-inside 0 --check-depth 0.002 --check-seam-gap 0.008 --check-mean-strain 0.05)
  set_tests_properties(drape_rumba_first_frames PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "checks: passed")
  # The glTF of a short run loads back with the right meshes, frames and animation.
  add_test(NAME drape_gltf COMMAND ${drape} ${scene} --frames 4 --out ${CMAKE_CURRENT_BINARY_DIR}/gltf-out
           --gltf ${CMAKE_CURRENT_BINARY_DIR}/gltf-out/drape.glb)
  add_executable(check_gltf check_gltf.cpp)
  target_link_libraries(check_gltf PRIVATE TinyGLTF::TinyGLTF)
  add_test(NAME drape_gltf_loads COMMAND check_gltf ${CMAKE_CURRENT_BINARY_DIR}/gltf-out/drape.glb 4 15656 12811)
  set_tests_properties(drape_gltf PROPERTIES LABELS cpu FIXTURES_SETUP drape_glb)
  if(OSMESA_FOUND AND STB_FOUND)
  # A PNG preview: the right size, and both the garment and the body visible.
  add_test(NAME drape_png COMMAND ${drape} ${scene} --frames 3 --out ${CMAKE_CURRENT_BINARY_DIR}/png-out
           --png-frames 2 --png-size 320)
  add_executable(check_png check_png.cpp)
  target_link_libraries(check_png PRIVATE PkgConfig::STB)
  add_test(NAME drape_png_shows_both COMMAND check_png ${CMAKE_CURRENT_BINARY_DIR}/png-out/frame_0002.png 320 400)
  set_tests_properties(drape_png PROPERTIES LABELS cpu FIXTURES_SETUP drape_png)
  set_tests_properties(drape_png_shows_both PROPERTIES LABELS cpu FIXTURES_REQUIRED drape_png)
  endif()
  set_tests_properties(drape_gltf_loads PROPERTIES LABELS cpu FIXTURES_REQUIRED drape_glb)
  # Bad input: each gives a clear error naming the file and the problem.
  set(data ${PROJECT_SOURCE_DIR}/tests/data)
  add_test(NAME drape_missing_file COMMAND ${drape} --body-sequence ${TRYON_SCENE_DIR}/rumba --garment /nonexistent.obj)
  set_tests_properties(drape_missing_file PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "/nonexistent.obj: no such file")
  add_test(NAME drape_bad_index COMMAND ${drape} --body-sequence ${TRYON_SCENE_DIR}/rumba --garment ${data}/bad_index.obj)
  set_tests_properties(drape_bad_index PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "bad_index.obj: .*vertex 99")
  add_test(NAME drape_nan_vertex COMMAND ${drape} --body-sequence ${TRYON_SCENE_DIR}/rumba --garment ${data}/nan_vertex.obj)
  set_tests_properties(drape_nan_vertex PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "nan_vertex.obj: vertex 3 is NaN or Inf")
  add_test(NAME drape_not_obj COMMAND ${drape} --body-sequence ${TRYON_SCENE_DIR}/rumba --garment ${data}/not_obj.obj)
  set_tests_properties(drape_not_obj PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "not_obj.obj: the OBJ has no vertices")
  add_test(NAME drape_changing_body COMMAND ${drape} --body-sequence ${data}/changing --garment ${data}/small_garment.obj)
  set_tests_properties(drape_changing_body PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "body1.obj: the body has 3 vertices and 1 triangles, frame 0 has 4 and 4")
endif()
