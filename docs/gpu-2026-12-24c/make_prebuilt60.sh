#!/usr/bin/env bash
# Makes what run60.sh carries, in /work/main at main: .deps; .prebuilt/main
# (the checkout's library, test_cuda and bench_cuda, Release, sm_90, from
# build/) and .prebuilt/t1024 (the same with batch-1024-threads.patch, built
# in a worktree at /tmp/t1024, whose binaries name /tmp/t1024/build/data:
# run60.sh links it to the tree on the device). About 4 minutes on this
# 2-core machine with the packages in place. Run it in a checkout of
# 36fe7c1: the patch is merged since a484481, so it no longer applies.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt60: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx /.prebuilt/ .git/info/exclude 2>/dev/null || echo /.prebuilt/ >> .git/info/exclude
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
copy() {  # copy BUILD_DIR DEST
  rm -rf "$2" && mkdir -p "$2"
  cp "$1"/tests/test_cuda "$1"/bench/bench_cuda "$1"/backends/cuda/libtryon_cuda.so "$2"/
}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda bench_cuda
copy build .prebuilt/main
bash docs/gpu-2026-12-24c/make_prebuilt_patch.sh t1024 docs/gpu-2026-12-24c/batch-1024-threads.patch
du -sh .prebuilt/main .prebuilt/t1024 .deps
