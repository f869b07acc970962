#!/usr/bin/env bash
# Run 49, one call (about 450 s): what run 48 left unfinished, 14 processes
# at once: racecheck of the four cluster-path cases (stopped by run 48's
# 480 s limit with 15 processes at a time), memcheck of the eight cases that
# run 48 did not reach, and test_cuda_backend under both tools. (The two
# Gauss-Seidel batches' racecheck, also stopped in run 48, is left out: run
# 40 passed it on 32003b6, and the Jacobi batches, which run the new batched
# rebuild with CUB instrumented, passed in run 48.) The device's compute-sanitizer; the
# same build (.prebuilt/batch) and carry as run48.sh.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/batch M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run49: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend PLAIN=0
export RACECHECK_KERNELS='fused_kernel cub for_each_chunks cluster'
export RACECHECK_MATCH='fused and multi-kernel paths agree|too large for a block|small fused single garment|cluster.s size'
export MEMCHECK_MATCH='threads a block|threads a query|a batch equals single runs|a batch with face collisions'
export EXTRA=$'memcheck-backend|memcheck||backend\nracecheck-backend|racecheck||backend'
export JOBS=16 LIMIT=${LIMIT:-420} LONG_LIMIT=${LIMIT:-420} TOTAL=${TOTAL:-430}
bash scripts/gpu_sanitize_all.sh > $OUT/sweep.log 2>&1
grep -vE '^NOT ' $OUT/sweep.log | cut -c1-260
