#!/usr/bin/env bash
# Run 51, one call (541 s on an H200; both cases stopped at 540 s): racecheck of the two
# cluster-path cases that runs 48 and 49 stopped at their limits ("the fused
# and multi-kernel paths agree", "a garment too large for a block"), alone,
# on the new build (.prebuilt/shared), with the kernels that have shared
# memory and the cluster kernel instrumented. Carry .prebuilt/shared and .deps.
# RACECHECK_KERNELS, LIMIT and TOTAL override what it instruments and its limits
# (run52.sh).
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/shared M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run51: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend PLAIN=0 MEMCHECK_MATCH='^$'
export RACECHECK_KERNELS=${RACECHECK_KERNELS:-fused_kernel cub for_each_chunks cluster}
export RACECHECK_MATCH='fused and multi-kernel paths agree|too large for a block'
export JOBS=2 LIMIT=${LIMIT:-540} TOTAL=${TOTAL:-545}
bash scripts/gpu_sanitize_all.sh > $OUT/sweep.log 2>&1
grep -vE '^NOT ' $OUT/sweep.log | cut -c1-260
