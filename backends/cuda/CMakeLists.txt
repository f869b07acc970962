# tryon::cuda: a shared library that instantiates the CUDA backend for the
# supported policies. Its public headers hold no CUDA headers, so a program
# built with plain g++ links it and runs on the GPU. The CUDA runtime is linked
# statically inside it.
add_library(tryon_cuda SHARED src/cuda_lbvh.cu src/cuda_simulator.cu)
add_library(tryon::cuda ALIAS tryon_cuda)
set_target_properties(tryon_cuda PROPERTIES
  OUTPUT_NAME tryon_cuda
  CUDA_ARCHITECTURES "${TRYON_CUDA_ARCHITECTURES}"
  CUDA_SEPARABLE_COMPILATION OFF
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET default)
target_include_directories(tryon_cuda
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tryon_cuda PUBLIC tryon::tryon PRIVATE CUDA::cudart_static)
# No FMA contraction: the GPU then computes the same arithmetic as the CPU
# reference, which makes the backend-equivalence tests tight.
target_compile_options(tryon_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --fmad=false -Xcompiler=-fopenmp -diag-suppress=20012,20013,20014,20015>)
install(TARGETS tryon_cuda EXPORT tryonTargets)
install(FILES include/tryon/cuda.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tryon)
