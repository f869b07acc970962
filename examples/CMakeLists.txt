add_executable(example_drape_sphere drape_sphere.cpp)
target_link_libraries(example_drape_sphere PRIVATE tryon::tryon)
add_executable(example_compare_solvers compare_solvers.cpp)
target_link_libraries(example_compare_solvers PRIVATE tryon::tryon)
add_executable(example_drape_batch drape_batch.cpp)
target_link_libraries(example_drape_batch PRIVATE tryon::tryon)
if(TRYON_HAVE_CUDA)
  target_compile_definitions(example_drape_batch PRIVATE TRYON_HAVE_CUDA)
  target_link_libraries(example_drape_batch PRIVATE tryon::cuda)
endif()

find_package(CLI11 CONFIG REQUIRED)
# PNG previews need OSMesa and stb (Debian: libosmesa6-dev, libstb-dev); without
# them tryon-drape builds without --png-frames, and says so when asked.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(STB IMPORTED_TARGET stb)
add_executable(tryon-drape tryon_drape.cpp)
target_compile_definitions(tryon-drape PRIVATE TRYON_DATA_DIR="${CMAKE_BINARY_DIR}/data")
target_link_libraries(tryon-drape PRIVATE tryon::io CLI11::CLI11)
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
                          ${TRYON_SCENE_DIR}/CesiumMan.gltf
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/data/cipc -DDEST=${TRYON_SCENE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/unpack_scene.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/data/cipc/Rumba_Dancing.tar.xz ${PROJECT_SOURCE_DIR}/data/cipc/dress_knife_drape.obj.xz
          ${PROJECT_SOURCE_DIR}/data/cesiumman/CesiumMan.gltf ${PROJECT_SOURCE_DIR}/cmake/unpack_scene.cmake
  COMMENT "Unpacking the Rumba scene")
add_custom_target(tryon_scene_data ALL DEPENDS ${TRYON_SCENE_DIR}/rumba/shell0.obj ${TRYON_SCENE_DIR}/CesiumMan.gltf)
add_dependencies(tryon-drape tryon_scene_data)

if(TRYON_BUILD_TESTS)
  set(drape $<TARGET_FILE:tryon-drape>)
  set(scenes ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
  # The shipped scene, first 11 frames: the parts of the quality bar that hold
  # today (see README: the strain bar of 2 % mean and 10 % max is not met yet,
  # so this guards the present 5 % mean against regressions).
  add_test(NAME drape_rumba_first_frames
    COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cpu --frames 11 --out ${CMAKE_CURRENT_BINARY_DIR}/test-out
            --metrics-csv ${CMAKE_CURRENT_BINARY_DIR}/test-out/metrics.csv
            --check-inside 0 --check-depth 0.002 --check-seam-gap 0.008 --check-mean-strain 0.05)
  set_tests_properties(drape_rumba_first_frames PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "checks: passed")
  # The same frames and checks with the Jacobi solver.
  add_test(NAME drape_rumba_jacobi_first_frames
    COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cpu --solver jacobi --frames 11 --no-frames
            --out ${CMAKE_CURRENT_BINARY_DIR}/jacobi-out
            --check-inside 0 --check-depth 0.002 --check-seam-gap 0.008 --check-mean-strain 0.05)
  set_tests_properties(drape_rumba_jacobi_first_frames PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "jacobi solver.*checks: passed")
  # The batch example: on the CPU where there is no GPU (CI), on the GPU otherwise.
  add_test(NAME example_drape_batch COMMAND example_drape_batch 3 10)
  set_tests_properties(example_drape_batch PROPERTIES PASS_REGULAR_EXPRESSION "3 pairs x 10 frames.*garment tables held: 1 for 3 pairs.*in contact after the last frame: [1-9][0-9]* over the 3 pairs.*pair 2: [0-9]+ feature points, [1-9][0-9]* in contact, inside 0")
  add_test(NAME example_drape_batch_usage COMMAND example_drape_batch 3x 10)
  set_tests_properties(example_drape_batch_usage PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "usage: example_drape_batch")
  # -4294967295 would wrap to 1 in an int.
  add_test(NAME example_drape_batch_wrap COMMAND example_drape_batch -4294967295 10)
  set_tests_properties(example_drape_batch_wrap PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "usage: example_drape_batch")
  add_test(NAME example_compare_solvers COMMAND example_compare_solvers 5)
  set_tests_properties(example_compare_solvers PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "5 iterations a frame.*gauss_seidel.*draped on a sphere +jacobi")
  add_test(NAME example_compare_solvers_usage COMMAND example_compare_solvers x)
  set_tests_properties(example_compare_solvers_usage PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "usage: example_compare_solvers")
  if(TRYON_HAVE_CUDA)
    # The shipped scene on the GPU by each frame path, with the CPU test's checks.
    foreach(path fused multi_kernel)
      add_test(NAME drape_rumba_gpu_${path}
        COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cuda --frame-path ${path} --frames 11
                --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/gpu-out-${path}
                --check-inside 0 --check-depth 0.002 --check-seam-gap 0.008 --check-mean-strain 0.05)
      set_tests_properties(drape_rumba_gpu_${path} PROPERTIES LABELS cuda
                           PASS_REGULAR_EXPRESSION "frame path: ${path}.*checks: passed")
    endforeach()
    add_test(NAME drape_rumba_gpu_jacobi
      COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cuda --solver jacobi --frames 11
              --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/gpu-out-jacobi
              --check-inside 0 --check-depth 0.002 --check-seam-gap 0.008 --check-mean-strain 0.05)
    set_tests_properties(drape_rumba_gpu_jacobi PROPERTIES LABELS cuda PASS_REGULAR_EXPRESSION "jacobi solver.*checks: passed")
    # With every GPU hidden (CUDA_VISIBLE_DEVICES=-1), on any machine: asking
    # for the GPU is a clear error (exit status 2), and auto runs on the CPU.
    add_test(NAME drape_no_device_cuda
      COMMAND ${CMAKE_COMMAND} -E env CUDA_VISIBLE_DEVICES=-1 $<TARGET_FILE:tryon-drape> --scene ${scenes}/rumba_dress.json
              --backend cuda --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/no-device-cuda)
    set_tests_properties(drape_no_device_cuda PROPERTIES LABELS cpu WILL_FAIL TRUE)
    add_test(NAME drape_no_device_cuda_message
      COMMAND ${CMAKE_COMMAND} -E env CUDA_VISIBLE_DEVICES=-1 $<TARGET_FILE:tryon-drape> --scene ${scenes}/rumba_dress.json
              --backend cuda --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/no-device-cuda)
    set_tests_properties(drape_no_device_cuda_message PROPERTIES LABELS cpu
                         PASS_REGULAR_EXPRESSION "tryon-drape: error: tryon: no usable CUDA device")
    add_test(NAME drape_no_device_auto
      COMMAND ${CMAKE_COMMAND} -E env CUDA_VISIBLE_DEVICES=-1 $<TARGET_FILE:tryon-drape> --scene ${scenes}/rumba_dress.json
              --backend auto --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/no-device-auto)
    set_tests_properties(drape_no_device_auto PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "backend cpu.*checks: passed")
  endif()
  # The same scene given by flags instead of the scene file, written as PLY.
  add_test(NAME drape_rumba_flags
    COMMAND ${drape} --body-sequence ${TRYON_SCENE_DIR}/rumba/shell*.obj --garment ${TRYON_SCENE_DIR}/dress_knife_drape.obj
            --garment-vertices 15656 --garment-offset 0,0.75,0 --stitches ${TRYON_SCENE_DIR}/dress_knife_stage.obj
            --weld 0 --attach-within 0.003 --attach-above 1.1 --backend cpu --frames 3 --cloth-format ply --write-body
            --out ${CMAKE_CURRENT_BINARY_DIR}/flags-out --check-inside 0)
  set_tests_properties(drape_rumba_flags PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "checks: passed"
                       FIXTURES_SETUP ply_frames)
  # Its PLY output read back: the body frames as a PLY sequence (a pattern),
  # the cloth of frame 1 as the garment.
  add_test(NAME drape_ply_sequence
    COMMAND ${drape} --body-sequence ${CMAKE_CURRENT_BINARY_DIR}/flags-out/body_*.ply
            --garment ${CMAKE_CURRENT_BINARY_DIR}/flags-out/cloth_0001.ply --weld 0 --backend cpu --no-frames
            --out ${CMAKE_CURRENT_BINARY_DIR}/ply-out)
  set_tests_properties(drape_ply_sequence PROPERTIES LABELS cpu FIXTURES_REQUIRED ply_frames
                       PASS_REGULAR_EXPRESSION "body 12811 vertices, 25472 triangles \\(mesh sequence\\), 2 frames.*checks: passed")
  # CesiumMan: the skinned glTF walk with the generated skirt, 13 frames. A guard
  # against regressions at the present level (16 vertices inside at worst,
  # between a hand and the hip, where the body's surfaces cross; mean strain
  # 3.2 %), not the quality bar.
  add_test(NAME drape_cesiumman_skirt
    COMMAND ${drape} --scene ${scenes}/cesiumman_skirt.json --backend cpu --frames 13 --no-frames
            --out ${CMAKE_CURRENT_BINARY_DIR}/cesium-out --check-inside 25 --check-mean-strain 0.05
            --metrics-csv ${CMAKE_CURRENT_BINARY_DIR}/cesium-out/metrics.csv
            --inside-csv ${CMAKE_CURRENT_BINARY_DIR}/cesium-out/inside.csv)
  # CesiumMan's surfaces cross at frame 0 (the README says where that leaves cloth inside).
  set_tests_properties(drape_cesiumman_skirt PROPERTIES LABELS cpu FIXTURES_SETUP cesium_csv PASS_REGULAR_EXPRESSION
                       "skinned glTF.*body at frame 0: 52 pairs of triangles pass through each other.*checks: passed")
  # --inside-csv has a row for each vertex that the metrics count inside, frame by frame.
  add_test(NAME drape_inside_csv
    COMMAND ${CMAKE_COMMAND} -DMETRICS=${CMAKE_CURRENT_BINARY_DIR}/cesium-out/metrics.csv
            -DINSIDE=${CMAKE_CURRENT_BINARY_DIR}/cesium-out/inside.csv -P ${PROJECT_SOURCE_DIR}/tests/check_inside_csv.cmake)
  set_tests_properties(drape_inside_csv PROPERTIES LABELS cpu FIXTURES_REQUIRED cesium_csv)
  # The pattern rest shape: strain measured against dress_knife_stage.obj.
  add_test(NAME drape_rumba_pattern_rest
    COMMAND ${drape} --scene ${scenes}/rumba_dress_pattern.json --backend cpu --frames 3 --no-frames
            --out ${CMAKE_CURRENT_BINARY_DIR}/pattern-out)
  set_tests_properties(drape_rumba_pattern_rest PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "rest shape given.*p50 / p99.*checks: passed")
  # The glTF of a short run loads back with the right meshes, frames and animation.
  add_test(NAME drape_gltf COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cpu --frames 4 --no-frames
           --out ${CMAKE_CURRENT_BINARY_DIR}/gltf-out --gltf ${CMAKE_CURRENT_BINARY_DIR}/gltf-out/drape.glb)
  add_executable(check_gltf check_gltf.cpp)
  target_link_libraries(check_gltf PRIVATE TinyGLTF::TinyGLTF)
  add_test(NAME drape_gltf_loads COMMAND check_gltf ${CMAKE_CURRENT_BINARY_DIR}/gltf-out/drape.glb 4 15656 12811)
  set_tests_properties(drape_gltf PROPERTIES LABELS cpu FIXTURES_SETUP drape_glb)
  set_tests_properties(drape_gltf_loads PROPERTIES LABELS cpu FIXTURES_REQUIRED drape_glb)
  if(OSMESA_FOUND AND STB_FOUND)
  # A PNG preview: the right size, and both the garment and the body visible.
  add_test(NAME drape_png COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cpu --frames 3 --no-frames
           --out ${CMAKE_CURRENT_BINARY_DIR}/png-out --png-frames 2 --png-size 320)
  add_executable(check_png check_png.cpp)
  target_link_libraries(check_png PRIVATE PkgConfig::STB)
  add_test(NAME drape_png_shows_both COMMAND check_png ${CMAKE_CURRENT_BINARY_DIR}/png-out/frame_0002.png 320 400)
  set_tests_properties(drape_png PROPERTIES LABELS cpu FIXTURES_SETUP drape_png)
  set_tests_properties(drape_png_shows_both PROPERTIES LABELS cpu FIXTURES_REQUIRED drape_png)
  # A frame that the run does not reach is an error, not a missing picture.
  add_test(NAME drape_png_frame_not_simulated COMMAND ${drape} --scene ${scenes}/rumba_dress.json --frames 4
           --png-frames 1,5 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/png5-out)
  set_tests_properties(drape_png_frame_not_simulated PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "--png-frames: frame 5 is not simulated \\(frames 1 to 3\\)")
  endif()
  # Bad input: each gives a clear error naming the file and the problem.
  set(data ${PROJECT_SOURCE_DIR}/tests/data)
  set(rumba --body-sequence ${TRYON_SCENE_DIR}/rumba)
  function(tryon_bad_input name regex)
    add_test(NAME ${name} COMMAND ${drape} ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS cpu PASS_REGULAR_EXPRESSION "${regex}")
  endfunction()
  tryon_bad_input(drape_missing_file "/nonexistent.obj: no such file" ${rumba} --garment /nonexistent.obj)
  tryon_bad_input(drape_bad_index "bad_index.obj: .*vertex 99" ${rumba} --garment ${data}/bad_index.obj)
  tryon_bad_input(drape_bad_ply "bad_index.ply: face 0 refers to vertex 5" ${rumba} --garment ${data}/bad_index.ply)
  tryon_bad_input(drape_fused_on_cpu "frame_path = fused needs a GPU backend" --scene ${scenes}/rumba_dress.json
                  --backend cpu --frame-path fused --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/fused-cpu-out)
  tryon_bad_input(drape_nan_vertex "nan_vertex.obj: vertex 3 is NaN or Inf" ${rumba} --garment ${data}/nan_vertex.obj)
  tryon_bad_input(drape_not_obj "not_obj.obj: the OBJ has no vertices" ${rumba} --garment ${data}/not_obj.obj)
  tryon_bad_input(drape_changing_body "body1.obj: the body has 3 vertices and 1 triangles, frame 0 has 4 and 4"
                  --body-sequence ${data}/changing --garment ${data}/small_garment.obj)
  tryon_bad_input(drape_gltf_no_skin "no_skin.gltf: no skinned mesh"
                  --body-gltf ${data}/no_skin.gltf --garment ${data}/small_garment.obj)
  tryon_bad_input(drape_gltf_malformed "malformed.gltf: not a readable glTF file"
                  --body-gltf ${data}/malformed.gltf --garment ${data}/small_garment.obj)
  tryon_bad_input(drape_scene_unknown_key "typo_scene.json: unknown key 'thicknes' in the scene"
                  --scene ${data}/typo_scene.json)
  tryon_bad_input(drape_scene_missing "/nonexistent.json: no such file" --scene /nonexistent.json)
  tryon_bad_input(drape_scene_garment_flag "--garment-offset describes a --garment file; with --scene, set it"
                  --scene ${scenes}/rumba_dress.json --garment-offset 0,0.1,0)
  tryon_bad_input(drape_too_many_frames "rumba_dress.json: 500 frames asked for, but the body has 121 from frame 0"
                  --scene ${scenes}/rumba_dress.json --frames 500 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/long-out)
  # A flag's value that the run cannot use is an error, never dropped for the scene's.
  tryon_bad_input(drape_negative_fps "--fps: must be > 0, got -3" --scene ${scenes}/rumba_dress.json --fps -3)
  tryon_bad_input(drape_bad_iterations "SimParams: iterations must be in \\[1, 10000\\], got -5"
                  --scene ${scenes}/rumba_dress.json --iterations -5 --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/it-out)
  tryon_bad_input(drape_frames_and_loop "give --frames or --loop, not both" --scene ${scenes}/rumba_dress.json
                  --frames 4 --loop 10)
  tryon_bad_input(drape_negative_weld "--weld: Value -1 not in range" ${rumba} --garment ${data}/small_garment.obj --weld -1)
  # The attachment flags override each garment of a scene (the shipped one attaches 2,620 vertices).
  add_test(NAME drape_scene_attach_flags COMMAND ${drape} --scene ${scenes}/rumba_dress.json --backend cpu
           --attach-above 1.3 --frames 2 --no-frames --out ${CMAKE_CURRENT_BINARY_DIR}/attach-out)
  set_tests_properties(drape_scene_attach_flags PROPERTIES LABELS cpu
                       PASS_REGULAR_EXPRESSION "851 stitches, 17 attached.*checks: passed")
  # --backend cuda: runs where a GPU is, and elsewhere says why it cannot (never a crash,
  # nor another CUDA call's failure).
  if(TRYON_HAVE_CUDA)
    set(no_gpu "checks: passed|tryon-drape: error: tryon: no usable CUDA device: [^\n]+")
  else()
    set(no_gpu "tryon-drape: error: tryon-drape was built without the CUDA backend")
  endif()
  tryon_bad_input(drape_backend_cuda "${no_gpu}" --scene ${scenes}/rumba_dress.json --frames 2 --no-frames
                  --backend cuda --out ${CMAKE_CURRENT_BINARY_DIR}/cuda-out)
endif()
