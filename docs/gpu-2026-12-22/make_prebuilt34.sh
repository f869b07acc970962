#!/usr/bin/env bash
# Makes what run34.sh and run35.sh run, on a machine without a GPU, in
# /work/main: make_prebuilt36.sh's builds (.prebuilt/lanes, .prebuilt/new,
# .deps), then .prebuilt/lineinfo, the branch's bench_cuda and library built
# with -lineinfo, for run35.sh's ncu. Run 34 also ran a build with
# -DTRYON_QUERY_LOAD_BOTH=0 (.prebuilt/nolb), a switch that the branch has
# dropped since (f06fb3b); this script as it made that build is at ae04da4.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
bash docs/gpu-2026-12-22/make_prebuilt36.sh
cmake -S .branch -B .branch/build-lineinfo -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS=-lineinfo > /dev/null
cmake --build .branch/build-lineinfo -j2 --target bench_cuda
mkdir -p .prebuilt/lineinfo
cp .branch/build-lineinfo/bench/bench_cuda .branch/build-lineinfo/backends/cuda/libtryon_cuda.so .prebuilt/lineinfo/
du -sh .prebuilt/lineinfo
