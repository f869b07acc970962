#!/usr/bin/env bash
# Makes what run38.sh runs, on a machine without a GPU (Release, sm_90), in
# /work/main, from main (whose library is the merged refit-chunks, 357548e's):
#  - .prebuilt/new: test_cuda, test_cuda_backend, bench_cuda and
#    libtryon_cuda.so (build/);
#  - .prebuilt/lineinfo: bench_cuda and the library built with -lineinfo
#    (build-lineinfo/), for run35.sh's ncu source counters;
#  - .deps (scripts/fetch_gpu_deps.sh).
# The binaries name their data by absolute paths under /work/main, which the
# run scripts remake on the device.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt38: run it in /work/main, not $(pwd -P)"; exit 1; }
for d in /.prebuilt/ /build-lineinfo/; do grep -qx "$d" .git/info/exclude 2>/dev/null || echo "$d" >> .git/info/exclude; done
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
build() {  # build DIR CUDA_FLAGS TARGETS...
  local dir=$1 flags=$2; shift 2
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_FLAGS="$flags" > /dev/null
  cmake --build "$dir" -j2 --target "$@"
}
build build "" test_cuda test_cuda_backend bench_cuda
mkdir -p .prebuilt/new .prebuilt/lineinfo
cp build/tests/test_cuda build/tests/test_cuda_backend build/bench/bench_cuda build/backends/cuda/libtryon_cuda.so .prebuilt/new/
build build-lineinfo -lineinfo bench_cuda
cp build-lineinfo/bench/bench_cuda build-lineinfo/backends/cuda/libtryon_cuda.so .prebuilt/lineinfo/
du -sh .prebuilt/new .prebuilt/lineinfo .deps
