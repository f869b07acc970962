#!/usr/bin/env bash
# Run 50, one call (about 560 s; not run yet): main's batch split into parts,
# then the racecheck that runs 48 and 49 left unfinished.
#  1. bench_cuda's BM_CesiumBatchParts (new; .prebuilt/parts/bench_cuda, built
#     on this tree's bench against .prebuilt/batch's library) beside
#     BM_CesiumBatch's same batch (1,056 pairs, 2 blocks a multiprocessor,
#     Gauss-Seidel), medians of 3 repetitions, in one process.
#  2. racecheck of the two cluster-path cases that runs 48 and 49 stopped
#     at their limits, alone, with what time is left.
# Run from the repository root with .prebuilt/batch, .prebuilt/parts and
# .deps carried. Logs in $OUT.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/batch M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run50: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
start=$(date +%s)
timeout 200 .prebuilt/parts/bench_cuda --benchmark_filter='BM_CesiumBatchParts|BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_out=$OUT/parts.json \
  --benchmark_out_format=json > $OUT/parts.txt 2>&1
echo "step 1: exit $?, $(( $(date +%s) - start )) s"
grep -E '_median' $OUT/parts.txt | sed -E 's/ +/ /g' | cut -c1-240
left=$(( 540 - ($(date +%s) - start) ))
[ $left -gt 120 ] || exit 0
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend PLAIN=0 MEMCHECK_MATCH='^$'
export RACECHECK_KERNELS='fused_kernel cub for_each_chunks cluster'
export RACECHECK_MATCH='fused and multi-kernel paths agree|too large for a block'
export JOBS=2 LIMIT=$(( left - 15 )) TOTAL=$(( left - 10 ))
bash scripts/gpu_sanitize_all.sh > $OUT/sweep.log 2>&1
grep -vE '^NOT ' $OUT/sweep.log | cut -c1-260
