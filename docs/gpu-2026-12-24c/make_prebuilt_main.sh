#!/usr/bin/env bash
# bash docs/gpu-2026-12-24c/make_prebuilt_main.sh, in /work/main: .deps
# (scripts/fetch_gpu_deps.sh) and .prebuilt/main, the checkout's
# test_cuda, bench_cuda and libtryon_cuda.so (Release, sm_90, from build/),
# after scripts/setup.sh. The run scripts of 2026-12-24 carry .prebuilt/main
# as the baseline; make_prebuilt_patch.sh builds the patched builds beside it.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt_main: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx /.prebuilt/ .git/info/exclude 2>/dev/null || echo /.prebuilt/ >> .git/info/exclude
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda bench_cuda
rm -rf .prebuilt/main && mkdir -p .prebuilt/main
cp build/tests/test_cuda build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so .prebuilt/main/
du -sh .prebuilt/main .deps
