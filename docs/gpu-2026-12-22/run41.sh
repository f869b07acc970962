#!/usr/bin/env bash
# Run 41, one call (about 250 s): the groups of lanes on the warp's own
# instructions (TileLanes: __ballot_sync and __shfl_sync on the group's
# mask, nth_lane predicated, in place of cooperative_groups' tile), two
# ways for the round's 32-bit minimum: __reduce_min_sync (.prebuilt/try,
# "redux") and a butterfly of __shfl_xor_sync (.prebuilt/tryb, "bfly"),
# against main (.prebuilt/new, make_prebuilt38.sh, "base"):
#  1. together: both builds' whole test_cuda and test_cuda_backend, memcheck
#     of try on the threads-a-query case and the brute-force case;
#  2. alone on the GPU, one process a build, medians of 3, base, redux,
#     bfly, then again: the 7K skirt's and the dress's frames with both
#     solvers (8 and 4 lanes a query), the nearest queries at 1 and 8 lanes.
# Run from the repository root with .prebuilt/new, .prebuilt/try,
# .prebuilt/tryb and .deps carried (make_prebuilt41.sh).
set -u
N=$(pwd -P)/.prebuilt/try NB=$(pwd -P)/.prebuilt/tryb B=$(pwd -P)/.prebuilt/new
source docs/gpu-2026-12-22/device_setup.sh
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
( export LD_LIBRARY_PATH=$N:$D
  job test_cuda 150 $N/test_cuda '[cuda]' &
  job test_cuda_backend 60 $N/test_cuda_backend &
  job mc-query-threads 150 "${MC[@]}" $N/test_cuda 'cuda: results do not depend on the threads a query' &
  job mc-nearest 150 "${MC[@]}" $N/test_cuda 'cuda: queries equal brute force exactly\, after build and refit' &
  LD_LIBRARY_PATH=$NB:$D job test_cuda-b 150 $NB/test_cuda '[cuda]' &
  LD_LIBRARY_PATH=$NB:$D job test_cuda_backend-b 60 $NB/test_cuda_backend &
  wait )
echo "(tests done at $(( $(date +%s) - start )) s)"
bench() {  # bench DIR LOG: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout 45 $1/bench_cuda --benchmark_filter="$ROWS" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $? at $(( $(date +%s) - start )) s"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/iterations:100.//; s/ +/ /g'
}
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_CudaNearest/points:(7000|100000)/triangles:10000/lanes:(1|8)/'
for k in 1 2; do
  bench $B base$k
  bench $N redux$k
  bench $NB bfly$k
done
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
