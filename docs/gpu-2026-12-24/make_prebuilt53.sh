#!/usr/bin/env bash
# Makes what run53.sh (and run52.sh) carry, in /work/main at main (without
# colour-weights.patch applied): .deps; .prebuilt/shared (main's library,
# test_cuda, test_cuda_backend and bench_cuda, Release, sm_90, from build/);
# .prebuilt/weights (the same with colour-weights.patch, built in a worktree
# at /tmp/weights, whose binaries name /tmp/weights/build/data and
# /tmp/weights/examples/scenes: run53.sh links /tmp/weights to the tree).
# With CLOCKS=1 also .prebuilt/clocks (stage-clocks.patch's library and
# stage_clocks, for run54.sh; about 1 minute more).
# With OLD=1 also .prebuilt/batch (fe201df, the code before the shared
# tables, in a worktree at /tmp/old), which docs/gpu-2026-12-22b/run50.sh
# compares with .prebuilt/shared. 2 min 40 s on this 2-core machine
# without OLD. Each call carries only what it runs: every build and .deps
# together (about 56 MB) with the tree (about 22 MB) are over the 64 MiB
# a call may carry.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt53: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx /.prebuilt/ .git/info/exclude 2>/dev/null || echo /.prebuilt/ >> .git/info/exclude
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
copy() {  # copy BUILD_DIR DEST
  rm -rf "$2" && mkdir -p "$2"
  cp "$1"/tests/test_cuda "$1"/tests/test_cuda_backend "$1"/bench/bench_cuda "$1"/backends/cuda/libtryon_cuda.so "$2"/
}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda test_cuda_backend bench_cuda
copy build .prebuilt/shared
git worktree remove --force /tmp/weights 2>/dev/null || rm -rf /tmp/weights
git worktree add --detach /tmp/weights HEAD
git -C /tmp/weights apply "$(pwd)/docs/gpu-2026-12-24/colour-weights.patch"
cmake -S /tmp/weights -B /tmp/weights/build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build /tmp/weights/build -j2 --target test_cuda test_cuda_backend bench_cuda
copy /tmp/weights/build .prebuilt/weights
if [ "${CLOCKS:-0}" = 1 ]; then
  # .prebuilt/clocks for run54.sh: the library with stage-clocks.patch and
  # TRYON_CUDA_STAGE_CLOCKS, and stage_clocks.cpp linked against it.
  git worktree remove --force /tmp/clocks 2>/dev/null || rm -rf /tmp/clocks
  git worktree add --detach /tmp/clocks HEAD
  git -C /tmp/clocks apply "$(pwd)/docs/gpu-2026-12-24/stage-clocks.patch"
  cmake -S /tmp/clocks -B /tmp/clocks/build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS=-DTRYON_CUDA_STAGE_CLOCKS \
    -DTRYON_BUILD_TESTS=OFF -DTRYON_BUILD_BENCH=OFF -DTRYON_BUILD_EXAMPLES=OFF > /dev/null
  cmake --build /tmp/clocks/build -j2 --target tryon_cuda
  rm -rf .prebuilt/clocks && mkdir -p .prebuilt/clocks
  cp /tmp/clocks/build/backends/cuda/libtryon_cuda.so .prebuilt/clocks/
  c++ -O2 -DNDEBUG -std=c++17 -fopenmp -DTRYON_CUDA_STAGE_CLOCKS -DTRYON_BENCH_DATA=\"/work/main/build/data\" \
    -DTRYON_BENCH_SCENES=\"/work/main/examples/scenes\" -Ibench -I/tmp/clocks/backends/cuda/include -Iinclude \
    -Ibackends/cpu/include -isystem /usr/include/eigen3 docs/gpu-2026-12-24/stage_clocks.cpp \
    -o .prebuilt/clocks/stage_clocks .prebuilt/clocks/libtryon_cuda.so -ltinyobjloader -ltinygltf -lgomp -lpthread
fi
if [ "${OLD:-0}" = 1 ]; then
  git worktree remove --force /tmp/old 2>/dev/null || rm -rf /tmp/old
  git worktree add --detach /tmp/old fe201df
  cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build /tmp/old/build -j2 --target test_cuda test_cuda_backend bench_cuda
  copy /tmp/old/build .prebuilt/batch
fi
du -sh .prebuilt/* .deps
