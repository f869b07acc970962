#!/usr/bin/env bash
# Run 36, one call (about 260 s): the branch refit-chunks after run 34
# (.prebuilt/new: the refit's counters in shared memory and its boxes
# through global memory, a build's refit on the plain walk, the feature
# points on groups of lanes, the 32-bit radius reduction, no both-loads)
# against main (.prebuilt/lanes, 95fa339's library):
#  1. alone on the GPU, one process a build, medians of 3: the target frames
#     (7K skirt and dress with both solvers, 100K and 1M with Jacobi), the
#     LBVH build and refit, the nearest queries, then the 1,056-walk
#     CesiumMan batch in a process of its own (run 34's processes ran out
#     of time before it);
#  2. together: the branch's whole test_cuda and test_cuda_backend, memcheck
#     on the refit, lanes, brute-force and CPU-agreement cases, and
#     racecheck on the refit kernel in chunks over the refit and brute-force
#     cases (run 34: 72 and 36 hazards with the boxes in shared memory).
# Run from the repository root with .prebuilt/new, .prebuilt/lanes and
# .deps carried (make_prebuilt36.sh). STEPS="1" or "2" runs one step.
set -u
N=$(pwd -P)/.prebuilt/new B=$(pwd -P)/.prebuilt/lanes
STEPS=${STEPS:-1 2}
source docs/gpu-2026-12-22/device_setup.sh
bench() {  # bench DIR LOG LIMIT FILTER: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout $3 $1/bench_cuda --benchmark_filter="$4" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $?"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
}
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[23]/fused:0/jacobi:1/threads:0/'
ROWS+='|BM_CudaLbvhBuild|BM_CudaLbvhRefit|BM_CudaNearest/points:(7000|100000)/triangles:10000/lanes:(1|8)/'
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0'
if [[ " $STEPS " == *" 1 "* ]]; then
  bench $N new 100 "$ROWS"
  bench $B head 100 "$ROWS"
  bench $N new_batch 40 "$BATCH"
  bench $B head_batch 40 "$BATCH"
  echo "(benchmarks done at $(( $(date +%s) - start )) s)"
fi
if [[ " $STEPS " == *" 2 "* ]]; then
  chunk_checks $N
  echo "(tests done at $(( $(date +%s) - start )) s)"
fi
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
