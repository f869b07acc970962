#!/usr/bin/env bash
# Makes .prebuilt/faces for run20.sh on a machine without a GPU: this tree's
# test_cuda, test_cuda_backend, bench_cuda and libtryon_cuda.so
# (Release, sm_90), and .deps (scripts/fetch_gpu_deps.sh). The binaries name
# their data by absolute paths under /work/main, which run20.sh remakes on
# the device, so this runs only in /work/main.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt20: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx '/.prebuilt/' .git/info/exclude 2>/dev/null || echo '/.prebuilt/' >> .git/info/exclude
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda test_cuda_backend bench_cuda
P=.prebuilt/faces
mkdir -p $P
cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so $P/
cp docs/gpu-2026-12-21/run20.sh .prebuilt/
du -sh .prebuilt .deps
