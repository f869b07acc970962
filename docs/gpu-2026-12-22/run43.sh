#!/usr/bin/env bash
# Run 43, one call (about 120 s): what the batch's rebuild frames cost, and
# where a query round's time goes.
#  1. The batches (HEAD's library, the batch benchmarks at 20 frames, two
#     rebuild cycles of 10): the median frame (no rebuild), the mean over
#     the cycles and the largest frame, device time, medians of 3.
#  2. run42.sh: ncu's per-instruction stall samples of the 7K skirt's query
#     stages and feature points (HEAD's library with -lineinfo).
# Run from the repository root with .prebuilt/head, .prebuilt/lineinfo and
# .deps carried (make_prebuilt43.sh).
set -u
H=$(pwd -P)/.prebuilt/head
source docs/gpu-2026-12-22/device_setup.sh
LD_LIBRARY_PATH=$H:$D timeout 150 $H/bench_cuda --benchmark_filter='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0|BM_RumbaBatch' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/batch.txt 2>&1
echo "batch: exit $? at $(( $(date +%s) - start )) s"
grep -E "median|rror" $LOGS/batch.txt | sed -E 's/iterations:20.manual_time_//; s/ +/ /g'
source docs/gpu-2026-12-22/run42.sh
