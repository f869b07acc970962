#!/usr/bin/env bash
# Makes .prebuilt/bisect for run25.sh on a machine without a GPU: this
# tree with cluster-bisect.patch applied, built with -DTRYON_PROBE_CLUSTER
# in /tmp/bcl (test_cuda, bench_cuda, libtryon_cuda.so; Release, sm_90).
# The patch is applied to a worktree, never to this checkout.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
[ "$(pwd -P)" = /work/main ] || { echo "make_bisect: run it in /work/main"; exit 1; }
rm -rf /tmp/bisect-src && git worktree add -f --detach /tmp/bisect-src HEAD > /dev/null
git -C /tmp/bisect-src apply "$PWD/docs/gpu-2026-12-21/cluster-bisect.patch"
cmake -S /tmp/bisect-src -B /tmp/bcl -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS=-DTRYON_PROBE_CLUSTER -DCMAKE_CUDA_FLAGS=-DTRYON_PROBE_CLUSTER > /dev/null
cmake --build /tmp/bcl -j2 --target test_cuda bench_cuda
mkdir -p .prebuilt/bisect
cp /tmp/bcl/tests/test_cuda /tmp/bcl/bench/bench_cuda /tmp/bcl/backends/cuda/libtryon_cuda.so .prebuilt/bisect/
cp docs/gpu-2026-12-21/run25.sh .prebuilt/
