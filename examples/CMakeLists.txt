add_executable(example_drape_sphere drape_sphere.cpp)
target_link_libraries(example_drape_sphere PRIVATE tryon::tryon)

find_package(tinyobjloader CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
add_executable(tryon-drape tryon_drape.cpp)
target_include_directories(tryon-drape PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tryon-drape PRIVATE tryon::tryon tinyobjloader::tinyobjloader CLI11::CLI11)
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
