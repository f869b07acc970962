#!/usr/bin/env bash
# Makes what run43.sh runs (Release, sm_90), in /work/main, at the commit
# checked out: .prebuilt/head (bench_cuda, test_cuda, test_cuda_backend
# and libtryon_cuda.so, from build/), .prebuilt/lineinfo (bench_cuda and
# the library with -lineinfo, from build-lineinfo/) and .deps.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt43: run it in /work/main, not $(pwd -P)"; exit 1; }
for d in /.prebuilt/ /build-lineinfo/; do grep -qx "$d" .git/info/exclude 2>/dev/null || echo "$d" >> .git/info/exclude; done
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
build() {  # build DIR CUDA_FLAGS TARGETS...
  local dir=$1 flags=$2; shift 2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS="$flags" > /dev/null
  cmake --build "$dir" -j2 --target "$@"
}
build build "" test_cuda test_cuda_backend bench_cuda
rm -rf .prebuilt/head .prebuilt/lineinfo && mkdir -p .prebuilt/head .prebuilt/lineinfo
cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so .prebuilt/head/
build build-lineinfo -lineinfo bench_cuda
cp build-lineinfo/bench/bench_cuda build-lineinfo/backends/cuda/libtryon_cuda.so .prebuilt/lineinfo/
du -sh .prebuilt/* .deps
