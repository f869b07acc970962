#!/usr/bin/env bash
# Makes what run59.sh carries, in /work/main at main: .deps; .prebuilt/main
# (the checkout's library, test_cuda and bench_cuda, Release, sm_90, from
# build/); .prebuilt/pipe and .prebuilt/lead (the same with
# pipelined-loop.patch and pipelined-lead.patch, built in worktrees at
# /tmp/pipe and /tmp/lead, whose binaries name /tmp/NAME/build/data:
# run59.sh links those to the tree on the device). About 6 minutes on this
# 2-core machine with the packages in place. test_cuda_backend is left out,
# to keep the carry under 64 MiB (about 65 MB with the tree, 64 MiB being
# 67.1 MB).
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
patched() {  # patched NAME PATCH: the patch's build in a worktree at /tmp/NAME, into .prebuilt/NAME
  git worktree remove --force "/tmp/$1" 2>/dev/null || rm -rf "/tmp/$1"
  git worktree add --detach "/tmp/$1" HEAD
  git -C "/tmp/$1" apply "$(pwd)/docs/gpu-2026-12-24b/$2"
  cmake -S "/tmp/$1" -B "/tmp/$1/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "/tmp/$1/build" -j2 --target test_cuda bench_cuda
  copy "/tmp/$1/build" ".prebuilt/$1"
}
patched pipe pipelined-loop.patch
patched lead pipelined-lead.patch
du -sh .prebuilt/* .deps
