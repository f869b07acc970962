#!/usr/bin/env bash
# Makes what run29.sh runs, on a machine without a GPU (Release, sm_90):
#  - .prebuilt/lanes: this tree's test_cuda, test_cuda_backend, bench_cuda
#    and libtryon_cuda.so (from build/);
#  - .prebuilt/base: bench_cuda and libtryon_cuda.so of BASE (default
#    b302452, the code before the lanes), built in the worktree .base;
#  - .deps (scripts/fetch_gpu_deps.sh).
# The binaries name their data by absolute paths under /work/main, which
# run29.sh remakes on the device, so this runs only in /work/main.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt29: run it in /work/main, not $(pwd -P)"; exit 1; }
for d in /.prebuilt/ /.base/; do grep -qx "$d" .git/info/exclude 2>/dev/null || echo "$d" >> .git/info/exclude; done
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda test_cuda_backend bench_cuda
mkdir -p .prebuilt/lanes .prebuilt/base
cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so .prebuilt/lanes/
BASE=${BASE:-b302452}
[ -d .base ] || git worktree add --detach .base "$BASE"
(cd .base && git checkout -q --detach "$BASE")
cmake -S .base -B .base/build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build .base/build -j2 --target bench_cuda
cp .base/build/bench/bench_cuda .base/build/backends/cuda/libtryon_cuda.so .prebuilt/base/
cp docs/gpu-2026-12-21/run29.sh .prebuilt/
du -sh .prebuilt/* .deps
