#!/usr/bin/env bash
# .prebuilt/parts/bench_cuda for run50.sh: this tree's bench/bench_cuda.cpp
# compiled as build/ compiles it and linked against .prebuilt/batch's
# library (make_prebuilt43.sh in docs/gpu-2026-12-22 makes it; the library
# sources are main's since). About 30 s here. Run from /work/main.
set -eu
[ -f .prebuilt/batch/libtryon_cuda.so ] || { echo "make_prebuilt50: no .prebuilt/batch (make_prebuilt43.sh)"; exit 1; }
mkdir -p .prebuilt/parts
c++ -DTRYON_BENCH_DATA=\"/work/main/build/data\" -DTRYON_BENCH_SCENES=\"/work/main/examples/scenes\" \
  -Ibackends/cuda/include -Iinclude -Ibackends/cpu/include -isystem /usr/include/eigen3 \
  -O3 -DNDEBUG -fopenmp -std=c++17 -c bench/bench_cuda.cpp -o /tmp/bench_cuda_parts.o
c++ -O3 /tmp/bench_cuda_parts.o -o .prebuilt/parts/bench_cuda .prebuilt/batch/libtryon_cuda.so \
  -lbenchmark -lgomp -lpthread -ltinyobjloader -ltinygltf
