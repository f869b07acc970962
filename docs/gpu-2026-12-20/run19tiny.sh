#!/usr/bin/env bash
# Run 19's smallest form (about 130 s), for a lease with little time left:
# one round of three benchmark rows, walk-reload's build (new) against the
# shipped one (head), then cluster_probe plainly and under racecheck (16
# blocks). Run from the repository root with .prebuilt and .deps carried.
set -u
L=$PWD/.prebuilt
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
ROUNDS=1 VARIANTS="new head" BENCH_TIMEOUT=${BENCH_TIMEOUT:-40} \
  FILTER='BM_RumbaFrame/garment:[02]/fused:0/jacobi:1/threads:0/|BM_RumbaBatch/pairs:132/jacobi:0|BM_CesiumBatch/pairs:528/' \
  bash $L/bench19.sh 2>&1 | grep -E 'exit|median|device:|rror' | sed -E 's/min_time:0.300.manual_time_//; s/ +/ /g'
echo "(benchmarks done at $(( $(date +%s) - start )) s)"
timeout 30 $L/cluster_probe 16; echo "probe-16: exit $?"
timeout 45 compute-sanitizer --tool racecheck --error-exitcode 9 $L/cluster_probe 16 2>&1 | tail -4
echo "probe-race-16: exit ${PIPESTATUS[0]}; (all done at $(( $(date +%s) - start )) s)"
