#!/usr/bin/env bash
# Makes what run41.sh runs, on a machine without a GPU (Release, sm_90), in
# /work/main, three builds in build/ in turn of this tree with cuda.cuh (the
# one file that 53e7498 changed in the code, moving TileLanes to the warp's
# instructions) taken from 53e7498 and its parent:
#  - .prebuilt/new ("base"): cuda.cuh as in the commit's parent;
#  - .prebuilt/try ("redux"): TileLanes::min(unsigned) as __reduce_min_sync
#    on the group's mask;
#  - .prebuilt/tryb ("bfly", what landed): the commit's cuda.cuh.
# cuda.cuh is restored at the end. The binaries name their data by absolute
# paths under /work/main/build, which the run scripts remake on the device.
# About 8 minutes a build on this repository's 2-core machine.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt41: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx /.prebuilt/ .git/info/exclude 2>/dev/null || echo /.prebuilt/ >> .git/info/exclude
git diff --quiet -- backends/cuda/include/tryon/backends/cuda.cuh || { echo "make_prebuilt41: cuda.cuh has changes"; exit 1; }
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
F=backends/cuda/include/tryon/backends/cuda.cuh
trap 'git checkout -q -- $F' EXIT
build_into() {  # build_into DEST
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build build -j2 --target test_cuda test_cuda_backend bench_cuda
  mkdir -p "$1"
  cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so "$1"/
}
git show 53e7498~1:$F > $F && build_into .prebuilt/new
git show 53e7498:$F > $F
sed -i 's|{ return butterfly_min(value); }  // the 32-bit one|{ return __reduce_min_sync(mask, value); }|' $F
grep -q '__reduce_min_sync(mask' $F && build_into .prebuilt/try
git show 53e7498:$F > $F && build_into .prebuilt/tryb
du -sh .prebuilt/new .prebuilt/try .prebuilt/tryb
