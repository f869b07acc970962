#!/usr/bin/env bash
# Run 62, one call (about 250 s): the batch kernel's block at one block a
# multiprocessor, 1,024 threads (main since a484481) against 768 and 896
# (batch-768-threads.patch, batch-896-threads.patch: more registers a
# thread, 80 and 72 against 64, and fewer threads; ptxas still spills, in
# README.md beside this). BM_CesiumBatch at 1,056 pairs, one block, both
# solvers, and BM_RumbaBatch, 132 pairs, both solvers (its default, one
# block): main, t768, t896; the two patches' whole test_cuda; then the rows
# again in the other order. Carry .prebuilt/main, .prebuilt/t768,
# .prebuilt/t896 and .deps (each patch built as make_prebuilt60.sh builds
# t1024, in a worktree at /tmp/tN).
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for t in t768 t896; do [ -e /tmp/$t ] || ln -s $M /tmp/$t; done
LOGS=/tmp/run62-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaBatch/pairs:132/'
for b in main t768 t896; do bench rows-${b}1 $R/.prebuilt/$b "$ROWS" 100; done
for b in t768 t896; do LD_LIBRARY_PATH=$R/.prebuilt/$b:$D job test_cuda-$b 150 $R/.prebuilt/$b/test_cuda & done
wait
save
for b in t896 t768 main; do bench rows-${b}2 $R/.prebuilt/$b "$ROWS" 100; done
echo "(all done at $(( $(date +%s) - start )) s)"
