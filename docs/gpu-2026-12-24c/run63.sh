#!/usr/bin/env bash
# Run 63, one short call (about 90 s) for an H100: the batch rows of main
# (one block of 1,024 threads a pair, .prebuilt/main) and of the main
# before it (.prebuilt/base, two blocks of 512 where they fit), the
# CesiumMan batch at each build's default (BM_CesiumBatchParts' whole
# frame, Gauss-Seidel) and the Rumba batch (both solvers), base, main, main,
# base. Carry .prebuilt/main, .prebuilt/base and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
# .prebuilt/base from make_prebuilt60.sh names /tmp/main/build/data.
[ -e /tmp/main ] || ln -s $M /tmp/main
LOGS=/tmp/run63-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
ROWS='BM_RumbaBatch/pairs:132/|BM_CesiumBatchParts/iterations:25/refreshes:2/feature_points:1/'
bench rows-base1 $R/.prebuilt/base "$ROWS" 60
bench rows-main1 $R/.prebuilt/main "$ROWS" 60
bench rows-main2 $R/.prebuilt/main "$ROWS" 60
bench rows-base2 $R/.prebuilt/base "$ROWS" 60
echo "(all done at $(( $(date +%s) - start )) s)"
