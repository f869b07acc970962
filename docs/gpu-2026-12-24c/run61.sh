#!/usr/bin/env bash
# Run 61, one call (about 200 s): main with batch-1024-threads.patch merged
# and one block a multiprocessor the default (.prebuilt/main) against the
# main before (.prebuilt/base, 36fe7c1's library, whose default was two
# blocks of 512 threads where they fit): the BM_RumbaBatch rows, which take
# the default, and the CesiumMan batch at its default (BM_CesiumBatchParts'
# whole frame); then the new main's whole test_cuda; then the rows again.
# Carry .prebuilt/main, .prebuilt/base and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
# .prebuilt/base from make_prebuilt60.sh names /tmp/main/build/data.
[ -e /tmp/main ] || ln -s $M /tmp/main
NEW=$R/.prebuilt/main BASE=$R/.prebuilt/base
LOGS=/tmp/run61-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
ROWS='BM_RumbaBatch/pairs:132/|BM_CesiumBatchParts/iterations:25/refreshes:2/feature_points:1/'
bench rows-base1 $BASE "$ROWS" 100
bench rows-new1 $NEW "$ROWS" 100
LD_LIBRARY_PATH=$NEW:$D job test_cuda-new 150 $NEW/test_cuda
save
bench rows-new2 $NEW "$ROWS" 100
bench rows-base2 $BASE "$ROWS" 100
echo "(all done at $(( $(date +%s) - start )) s)"
