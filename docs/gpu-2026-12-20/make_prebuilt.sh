#!/usr/bin/env bash
# Makes what run19.sh and run19tiny.sh carry, on a machine without a GPU
# (about 11 minutes on 2 cores from nothing): .deps (scripts/fetch_gpu_deps.sh)
# and .prebuilt, which holds
#   the shipped build's test_cuda, test_cuda_backend, bench_cuda and
#   libtryon_cuda.so (from build/);
#   new/: the same four, built with walk-reload.patch applied (worktree
#   .base_walk);
#   base/: f77e5aa's bench_cuda and libtryon_cuda.so (worktree .base);
#   cluster_probe, and the scripts the calls run.
# The binaries name their data by absolute paths under /work/main, which
# bench19.sh remakes on the device, so this runs only in /work/main.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx '/.prebuilt/' .git/info/exclude 2>/dev/null || echo '/.prebuilt/' >> .git/info/exclude
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
build() {  # build DIR TARGET...
  local dir=$1; shift
  cmake -S "$dir" -B "$dir/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$dir/build" -j2 --target "$@" > "$dir/build/prebuilt.log" 2>&1 ||
    { tail -30 "$dir/build/prebuilt.log"; exit 1; }
}
git worktree prune
[ -d .base ] || git worktree add -f --detach .base f77e5aa
if [ ! -d .base_walk ]; then
  git worktree add -f --detach .base_walk HEAD
  git -C .base_walk apply "$PWD/docs/gpu-2026-12-20/walk-reload.patch"
fi
# A worktree left from before must be this HEAD's code with the patch and
# nothing else, or new/ would not measure the patch alone: its uncommitted
# change must be the patch exactly (same patch id).
patch_id() { git patch-id --stable | cut -d' ' -f1; }
[ "$(git -C .base_walk diff HEAD | patch_id)" = "$(patch_id < docs/gpu-2026-12-20/walk-reload.patch)" ] ||
  { echo "make_prebuilt: .base_walk holds other changes than walk-reload.patch; remove it (git worktree remove --force .base_walk)"; exit 1; }
git diff --quiet HEAD "$(git -C .base_walk rev-parse HEAD)" -- include backends tests bench examples cmake CMakeLists.txt ||
  { echo "make_prebuilt: .base_walk is not at this HEAD's code; remove it (git worktree remove --force .base_walk)"; exit 1; }
cuda_targets=(test_cuda test_cuda_backend bench_cuda)
build . "${cuda_targets[@]}"
build .base_walk "${cuda_targets[@]}"
build .base bench_cuda
P=.prebuilt
mkdir -p $P/new $P/base
for pair in ".:$P" ".base_walk:$P/new"; do
  src=${pair%%:*} dst=${pair#*:}
  cp "$src"/build/tests/test_cuda "$src"/build/tests/test_cuda_backend "$src"/build/bench/bench_cuda \
     "$src"/build/backends/cuda/libtryon_cuda.so "$dst"/
done
cp .base/build/bench/bench_cuda .base/build/backends/cuda/libtryon_cuda.so $P/base/
cp docs/gpu-2026-12-17/run18.sh docs/gpu-2026-12-18/bench19.sh docs/gpu-2026-12-19/all.sh \
   docs/gpu-2026-12-20/run19.sh docs/gpu-2026-12-20/run19tiny.sh $P/
"${CUDACXX:-nvcc}" -O2 -arch=sm_90 -o $P/cluster_probe docs/gpu-2026-12-20/cluster_probe.cu
du -sh $P .deps
