#!/usr/bin/env bash
# Run 53, one call (about 450 s; not run yet): colour-weights.patch (each
# Gauss-Seidel constraint's inverse masses, stiffness and compliance in a
# 16-byte record beside its own, so that a colour's projection waits on one
# level of loads, not two) against main, on the rows it can move:
#  1. BM_CesiumBatch, 1,056 walks, Gauss-Seidel, 2 blocks a multiprocessor,
#     and BM_RumbaBatch, 132 dances, Gauss-Seidel: main, weights, weights,
#     main, one process each;
#  2. the single-garment Gauss-Seidel frames (7K skirt, dress, 100K skirt)
#     and the 7K skirt's Jacobi frame (which the patch leaves as it was),
#     in the same order;
#  3. the patched build's whole test_cuda, and memcheck on its two
#     Gauss-Seidel batch cases.
# Merge the patch if its tests pass and no row is slower.
# QUICK=1 (about 100 s): only the CesiumMan batch, one process a build, and
# the patched build's test_cuda. ROUNDS=1: steps 1 and 2 with one process a
# build (main, weights), about 300 s in all.
# Run from the repository root, carrying .prebuilt/shared, .prebuilt/weights
# and .deps (make_prebuilt53.sh makes them). Logs in $OUT (few files: the
# device tool brings back a limited count).
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start; /work/main, .deps, the scene
[ -e /tmp/weights ] || ln -s $M /tmp/weights
MAIN=$R/.prebuilt/shared NEW=$R/.prebuilt/weights
L=/tmp/run53-logs; mkdir -p $L
bench() {  # LABEL LIBDIR FILTER LIMIT
  LD_LIBRARY_PATH=$2:$D timeout $4 "$2/bench_cuda" --benchmark_filter="$3" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true > $L/$1.txt 2>&1
  echo "$1: exit $? at $(( $(date +%s) - start )) s"
  grep -E '_median|rror' $L/$1.txt | sed -E 's/min_time:0.300.manual_time_//; s/iterations:20.manual_time_//; s/ +/ /g' | cut -c1-240
}
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0|BM_RumbaBatch/pairs:132/jacobi:0'
ROWS='BM_RumbaFrame/garment:[012]/fused:0/jacobi:0/threads:0/|BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
export LD_LIBRARY_PATH=$NEW:$D
if [ "${QUICK:-0}" = 1 ]; then
  BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0'
  bench batch-main1 $MAIN "$BATCH" 60
  bench batch-new1 $NEW "$BATCH" 60
  job test_cuda-weights 60 $NEW/test_cuda
  echo "(all done at $(( $(date +%s) - start )) s)"
  tar czf $OUT/logs.tgz -C $L .
  exit 0
fi
bench batch-main1 $MAIN "$BATCH" 100
bench batch-new1 $NEW "$BATCH" 100
[ "${ROUNDS:-2}" = 1 ] || { bench batch-new2 $NEW "$BATCH" 100; bench batch-main2 $MAIN "$BATCH" 100; }
bench rows-main1 $MAIN "$ROWS" 60
bench rows-new1 $NEW "$ROWS" 60
[ "${ROUNDS:-2}" = 1 ] || { bench rows-new2 $NEW "$ROWS" 60; bench rows-main2 $MAIN "$ROWS" 60; }
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
job test_cuda-weights 150 $NEW/test_cuda &
# Catch2 reads a comma in a name as "or": escaped.
job memcheck-gs2 150 "${MC[@]}" $NEW/test_cuda 'cuda: a batch equals single runs\, Gauss-Seidel\, 2 blocks a multiprocessor' &
job memcheck-gs1 150 "${MC[@]}" $NEW/test_cuda 'cuda: a batch equals single runs\, Gauss-Seidel\, 1 block a multiprocessor' &
wait
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $L .
