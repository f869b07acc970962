#!/usr/bin/env bash
# Makes what run59.sh carries, in /work/main at main: .deps; .prebuilt/main
# (the checkout's library, test_cuda and bench_cuda, Release, sm_90, from
# build/); .prebuilt/pipe (the same with pipelined-loop.patch, built in a
# worktree at /tmp/pipe, whose binaries name /tmp/pipe/build/data:
# run59.sh links /tmp/pipe to the tree on the device). About 17 minutes on
# this 2-core machine from nothing (two builds of the CUDA library).
# test_cuda_backend is left out, to keep the carry under 64 MiB (about 54 MB
# with the tree).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt59: run it in /work/main, not $(pwd -P)"; exit 1; }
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
git worktree remove --force /tmp/pipe 2>/dev/null || rm -rf /tmp/pipe
git worktree add --detach /tmp/pipe HEAD
git -C /tmp/pipe apply "$(pwd)/docs/gpu-2026-12-24b/pipelined-loop.patch"
cmake -S /tmp/pipe -B /tmp/pipe/build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build /tmp/pipe/build -j2 --target test_cuda bench_cuda
copy /tmp/pipe/build .prebuilt/pipe
du -sh .prebuilt/* .deps
