#!/usr/bin/env bash
# bash docs/gpu-2026-12-24c/make_prebuilt_patch.sh NAME PATCH [BASE], in
# /work/main: builds BASE (default HEAD) with PATCH applied (none: no
# patch; Release, sm_90) in a worktree at /tmp/NAME and copies its test_cuda, bench_cuda and libtryon_cuda.so to
# .prebuilt/NAME. Its binaries name /tmp/NAME/build/data; the run scripts
# link /tmp/NAME to the tree on the device. Run scripts/setup.sh and
# scripts/fetch_gpu_deps.sh first (make_prebuilt_main.sh does). About 2
# minutes here with the packages in place.
set -euo pipefail
[ $# = 2 ] || [ $# = 3 ] || { echo "usage: make_prebuilt_patch.sh NAME PATCH|none [BASE]"; exit 1; }
name=$1 base=${3:-HEAD}
patch=none; [ "$2" = none ] || patch=$(realpath "$2")
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_prebuilt_patch: run it in /work/main, not $(pwd -P)"; exit 1; }
grep -qx /.prebuilt/ .git/info/exclude 2>/dev/null || echo /.prebuilt/ >> .git/info/exclude
git worktree remove --force "/tmp/$name" 2>/dev/null || rm -rf "/tmp/$name"
git worktree add --detach "/tmp/$name" "$base"
[ "$patch" = none ] || git -C "/tmp/$name" apply "$patch"
cmake -S "/tmp/$name" -B "/tmp/$name/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "/tmp/$name/build" -j2 --target test_cuda bench_cuda
rm -rf ".prebuilt/$name" && mkdir -p ".prebuilt/$name"
cp "/tmp/$name"/build/tests/test_cuda "/tmp/$name"/build/bench/bench_cuda \
  "/tmp/$name"/build/backends/cuda/libtryon_cuda.so ".prebuilt/$name"/
du -sh ".prebuilt/$name"
