#!/usr/bin/env bash
# One call for a lease of about 560 s: the sanitizer pass over every cuda
# case (run18.sh, bounded by TOTAL, default 380 s; it includes a plain run
# of all of test_cuda), then one round of the benchmarks against f77e5aa's
# (bench19.sh: the batches and the 7K skirt's and the dress's Jacobi frames).
# Run from the repository root with .prebuilt and .deps carried.
set -u
L=$PWD/.prebuilt
start=$(date +%s)
TOTAL=${TOTAL:-380} LONG_LIMIT=${LONG_LIMIT:-370} bash $L/run18.sh 2>&1 | tail -${TAIL:-80}
mkdir -p $OUT/logs && cp -r /tmp/tryon-sanitize-logs/* $OUT/logs/ 2>/dev/null
echo "(sanitizer pass done at $(( $(date +%s) - start )) s)"
ROUNDS=1 FILTER="${FILTER:-Batch|BM_RumbaFrame/garment:[01]/fused:0/jacobi:1}" BENCH_TIMEOUT=${BENCH_TIMEOUT:-70} bash $L/bench19.sh
echo "(all done at $(( $(date +%s) - start )) s)"
