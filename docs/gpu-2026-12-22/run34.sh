#!/usr/bin/env bash
# Run 34, one call (about 480 s): this tree's build (.prebuilt/new: a
# traversal round's 32-bit radius reduction and both loads, the feature
# points on groups of lanes, the refit in chunks) against HEAD's
# (.prebuilt/lanes, 95fa339) and this tree with both loads off
# (.prebuilt/nolb, -DTRYON_QUERY_LOAD_BOTH=0):
#  1. alone on the GPU, one process a build, medians of 3: the target frames
#     (7K skirt and dress with both solvers, 100K and 1M with Jacobi), the
#     1,056-walk CesiumMan batch, the LBVH build and refit, the nearest
#     queries;
#  2. ncu's time of every kernel of the 7K skirt's Jacobi frames, new and
#     HEAD, graphs off;
#  3. together: the new build's whole test_cuda and test_cuda_backend, and
#     scripts/gpu_sanitize_all.sh on it (memcheck over every case, racecheck
#     on the refit kernel in chunks over the LBVH and lanes cases).
# Run from the repository root with .prebuilt/new, .prebuilt/lanes,
# .prebuilt/nolb and .deps carried. STEPS (default "1 3": the ncu step left out, for device time) picks steps.
# (The nolb build runs the Jacobi frames and the nearest queries only.)
# Kept as run 34 ran it but for the sanitizer names (escaped, in
# chunk_checks): make_prebuilt34.sh no longer makes .prebuilt/nolb (the
# branch has dropped the switch), so steps 1 and 2 need ae04da4's script.
set -u
N=$(pwd -P)/.prebuilt/new B=$(pwd -P)/.prebuilt/lanes L=$(pwd -P)/.prebuilt/nolb
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
STEPS=${STEPS:-1 3}
source docs/gpu-2026-12-22/device_setup.sh
bench() {  # bench DIR LOG FILTER: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout ${BENCH_LIMIT:-80} $1/bench_cuda --benchmark_filter="$3" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $?"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
}
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[23]/fused:0/jacobi:1/threads:0/'
ROWS+='|BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0|BM_CudaLbvhBuild|BM_CudaLbvhRefit'
ROWS+='|BM_CudaNearest/points:(7000|100000)/triangles:10000/lanes:(1|8)/'
if [[ " $STEPS " == *" 1 "* ]]; then
  bench $N new "$ROWS"
  bench $B head "$ROWS"
  LOAD_ROWS='BM_RumbaFrame/garment:[0-3]/fused:0/jacobi:1/threads:0/|BM_CudaNearest/points:(7000|100000)/triangles:10000/lanes:(1|8)/'
  bench $L nolb "$LOAD_ROWS"
  echo "(benchmarks done at $(( $(date +%s) - start )) s)"
fi
profile() {  # profile NAME DIR BENCHMARK
  TRYON_CUDA_GRAPHS=0 LD_LIBRARY_PATH=$2:$D timeout 90 $NCU --clock-control none --cache-control none \
    --metrics gpu__time_duration.sum --csv --print-units base $2/bench_cuda --benchmark_filter="$3" \
    --benchmark_min_time=0.05 > $LOGS/$1.csv 2>&1
  echo "$1: exit $?"
  python3 $M/scripts/ncu_table.py $LOGS/$1.csv FeaturePoints > $LOGS/$1.txt 2>&1
  head -14 $LOGS/$1.txt; grep total $LOGS/$1.txt
  gzip $LOGS/$1.csv
}
if [[ " $STEPS " == *" 2 "* ]]; then
  profile ncu_7k_new $N 'BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
  profile ncu_7k_head $B 'BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
  echo "(profiles done at $(( $(date +%s) - start )) s)"
fi
if [[ " $STEPS " == *" 3 "* ]]; then
  export LD_LIBRARY_PATH=$N:$D
  job test_cuda_backend 100 $N/test_cuda_backend &
  TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend RACECHECK_KERNELS=for_each_chunks \
    RACECHECK_MATCH='LBVH|topology|brute force|threads a query|agrees with the CPU' \
    JOBS=${JOBS:-14} LIMIT=${LIMIT:-190} TOTAL=${TOTAL:-200} OUT=$LOGS bash scripts/gpu_sanitize_all.sh
  wait
  echo "(tests done at $(( $(date +%s) - start )) s)"
fi
# The short form (STEPS="1q 3q", about 270 s, for a session low on device
# time): new and HEAD's benchmarks only; then together the whole test_cuda,
# test_cuda_backend, memcheck on the refit, lanes and brute-force cases and
# racecheck on the refit kernel in chunks over the refit case.
if [[ " $STEPS " == *" 1q "* ]]; then
  bench $N new "$ROWS"
  bench $B head "$ROWS"
  echo "(benchmarks done at $(( $(date +%s) - start )) s)"
fi
if [[ " $STEPS " == *" 3q "* ]]; then
  chunk_checks $N  # run 34 ran these with the commas unescaped: 4 matched no test
  echo "(tests done at $(( $(date +%s) - start )) s)"
fi
# The tiny form (STEPS="1t 3t", about 180 s): the Jacobi frames of the 7K
# skirt and the dress and the LBVH refit, new and HEAD; then together the
# whole test_cuda, and memcheck and racecheck (the refit kernel) on the
# LBVH case.
if [[ " $STEPS " == *" 1t "* ]]; then
  TINY='BM_RumbaFrame/garment:[01]/fused:0/jacobi:1/threads:0/|BM_CudaLbvhRefit'
  BENCH_LIMIT=40 bench $N new "$TINY"
  BENCH_LIMIT=40 bench $B head "$TINY"
  echo "(benchmarks done at $(( $(date +%s) - start )) s)"
fi
if [[ " $STEPS " == *" 3t "* ]]; then
  export LD_LIBRARY_PATH=$N:$D
  job test_cuda 125 $N/test_cuda &
  job mc-topology 125 compute-sanitizer --tool memcheck --error-exitcode 9 $N/test_cuda 'cuda: same Morton keys\, topology and boxes as the CPU backend' &
  job rc-topology 125 env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=for_each_chunks $N/test_cuda 'cuda: same Morton keys\, topology and boxes as the CPU backend' &
  wait
  echo "(tests done at $(( $(date +%s) - start )) s)"
fi
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
