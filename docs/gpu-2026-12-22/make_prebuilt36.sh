#!/usr/bin/env bash
# Makes what run36.sh runs, on a machine without a GPU (Release, sm_90), in
# /work/main (make_prebuilt34.sh runs it, then one build more for run35.sh):
#  - .prebuilt/lanes: main's test_cuda, test_cuda_backend, bench_cuda and
#    libtryon_cuda.so (build/; main's library is 95fa339's);
#  - .prebuilt/new: the same four of the branch refit-chunks (or, where the
#    checkout lacks the branch, of main with docs/gpu-2026-12-22/
#    refit-chunks.patch applied), built in the worktree .branch;
#  - .deps (scripts/fetch_gpu_deps.sh).
# Since the merge (32003b6) main holds the branch, and the patch that this
# script applies where the checkout lacks the branch is gone (it is at
# 984f6de): for main's builds use make_prebuilt38.sh.
# The binaries name their data by absolute paths under /work/main, which the
# run scripts remake on the device. On this repository's 2-core machine the
# four builds of make_prebuilt34.sh took 9 minutes in all on 2026-12-22.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt36: run it in /work/main, not $(pwd -P)"; exit 1; }
for d in /.prebuilt/ /.branch/; do grep -qx "$d" .git/info/exclude 2>/dev/null || echo "$d" >> .git/info/exclude; done
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j2 --target test_cuda test_cuda_backend bench_cuda
mkdir -p .prebuilt/lanes .prebuilt/new
cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so .prebuilt/lanes/
if [ ! -d .branch ]; then
  if git rev-parse -q --verify refit-chunks > /dev/null; then
    git worktree add --detach .branch refit-chunks
  else
    git worktree add --detach .branch HEAD
    (cd .branch && git apply docs/gpu-2026-12-22/refit-chunks.patch)
  fi
fi
# An existing worktree is moved to the branch's head, where the checkout has
# the branch. The branch's builds name their data under .branch: the same
# files.
if git rev-parse -q --verify refit-chunks > /dev/null; then (cd .branch && git checkout -q --detach refit-chunks); fi
build_branch() {  # build_branch DIR CUDA_FLAGS TARGETS...
  local dir=$1 flags=$2; shift 2
  cmake -S .branch -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS="$flags" > /dev/null
  cmake --build "$dir" -j2 --target "$@"
}
build_branch .branch/build "" test_cuda test_cuda_backend bench_cuda
cp .branch/build/tests/test_cuda .branch/build/tests/test_cuda_backend .branch/build/bench/bench_cuda \
  .branch/build/backends/cuda/libtryon_cuda.so .prebuilt/new/
du -sh .prebuilt/lanes .prebuilt/new .deps
