#!/usr/bin/env bash
# Run 46, one call (about 150 s; cut to fit the session's last device
# time): the fused colours' records loaded one
# constraint ahead (strided_ahead, the branch `ahead`, .prebuilt/ahead)
# against main (.prebuilt/batch, main's library at fe201df):
#  1. ahead's test_cuda cases that run the fused paths (batches and the
#     cluster), and memcheck of one batch case;
#  2. alone on the GPU, one process a build, medians of 3: the two
#     Gauss-Seidel batches (main, then ahead).
# Run from the repository root with .prebuilt/batch, .prebuilt/ahead and
# .deps carried.
set -u
A=$(pwd -P)/.prebuilt/ahead B=$(pwd -P)/.prebuilt/batch
source docs/gpu-2026-12-22/device_setup.sh
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
( export LD_LIBRARY_PATH=$A:$D
  job test_cuda-ahead-batch 150 $A/test_cuda '[batch]' &
  job test_cuda-ahead-fused 150 $A/test_cuda 'cuda: the fused and multi-kernel paths agree' &
  job mc-ahead-batch 150 "${MC[@]}" $A/test_cuda 'cuda: a batch equals single runs\, Gauss-Seidel\, 2 blocks a multiprocessor' &
  wait )
echo "(tests done at $(( $(date +%s) - start )) s)"
bench() {  # bench DIR LOG: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout 80 $1/bench_cuda --benchmark_filter="$ROWS" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $? at $(( $(date +%s) - start )) s"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/iterations:20.manual_time_//; s/min_time:0.300.manual_time_//; s/ +/ /g'
}
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0|BM_RumbaBatch/pairs:132/jacobi:0'
bench $B main1
bench $A ahead1
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
