#!/usr/bin/env bash
# Run 39, one call (about 360 s): racecheck on main after the merge with
# every kernel that has shared memory instrumented, but the cluster kernel:
# the batch kernel (fused_kernel, with BlockExec's count), CUB's and the
# refit in chunks (for_each_chunks; run 38 instrumented it alone). Every
# `cuda` case but the four cluster-path ones (racecheck fails on the cluster
# kernel, runs 17 to 26) and the two Gauss-Seidel batches (over 390 s each
# in run 24; "a small skinned batch for racecheck" runs the batch kernel's
# every phase with both solvers), and test_cuda_backend; no memcheck (run
# 38: 0 errors in every case); the whole test_cuda plainly.
# Run from the repository root with .prebuilt/new and .deps carried
# (make_prebuilt38.sh). Logs in $OUT/sanitize-logs.tgz. SKIP, JOBS, LIMIT and
# TOTAL may be set (run40.sh does).
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/new M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run39: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend
export RACECHECK_KERNELS='fused_kernel cub for_each_chunks' MEMCHECK_MATCH='^$'
export SKIP=${SKIP-'fused and multi-kernel paths agree|too large for a block|small fused single garment|cluster.s size|Gauss-Seidel, [12] block'}
export JOBS=${JOBS:-15} LIMIT=${LIMIT:-330} TOTAL=${TOTAL:-350}
bash scripts/gpu_sanitize_all.sh 2>&1 | grep -vE '^racecheck-[0-9]+[|].*SUMMARY: 0 hazards.*All tests passed'
