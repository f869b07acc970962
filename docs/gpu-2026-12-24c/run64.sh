#!/usr/bin/env bash
# Run 64, one call (about 250 s): two blocks a multiprocessor of more
# threads than main's 512, at fewer registers a thread, against main's one
# block of 1,024 (64 registers):
#  - t2x1024 (batch-2x1024-threads.patch): two blocks of 1,024, 2,048
#    threads, the most a multiprocessor runs, at 32 registers each. ptxas
#    (scripts/kernel_registers.sh) spills 2,304 / 2,980 bytes (stored /
#    loaded) with Gauss-Seidel, 1,820 / 2,268 with Jacobi, against 540 / 744
#    and 308 / 456 at 64;
#  - t2x768 (batch-2x768-threads.patch): two blocks of 768, 1,536 threads,
#    at 40 registers: spills 1,876 / 2,388 and 1,328 / 1,740.
# Two 7K skirts' positions (172 KB) fit one multiprocessor's shared memory.
# The patches' 1-block rows run main's code: a control in the same process.
#  1. BM_CesiumBatch at 1,056 pairs, 1 and 2 blocks, both solvers: main,
#     t2x1024, t2x768;
#  2. both patches' whole test_cuda and memcheck on their 2-block batch cases;
#  3. step 1 again in the reverse order.
# QUICK=1: step 1 alone (about 70 s), so that a machine taken back costs
# less; CHECKS=1: step 2 alone.
# Carry .prebuilt/main (a484481 or later: make_prebuilt_main.sh), .prebuilt/t2x1024,
# .prebuilt/t2x768 (make_prebuilt_patch.sh NAME PATCH) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for n in t2x1024 t2x768; do [ -e /tmp/$n ] || ln -s $M /tmp/$n; done
MAIN=$R/.prebuilt/main A=$R/.prebuilt/t2x1024 B=$R/.prebuilt/t2x768
LOGS=/tmp/run64-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/'
if [ "${CHECKS:-0}" != 1 ]; then
  bench rows-main1 $MAIN "$ROWS" 100
  bench rows-t2x10241 $A "$ROWS" 100
  bench rows-t2x7681 $B "$ROWS" 100
  [ "${QUICK:-0}" = 1 ] && { echo "(quick: done at $(( $(date +%s) - start )) s)"; exit 0; }
fi
batch_checks $A t2x1024 'Gauss-Seidel\, 2' 'Jacobi\, 2'
wait
for f in $LOGS/memcheck-Gauss-Seidel.log $LOGS/memcheck-Jacobi.log; do mv "$f" "${f%.log}-t2x1024.log"; done
batch_checks $B t2x768 'Gauss-Seidel\, 2' 'Jacobi\, 2'
wait
for f in $LOGS/memcheck-Gauss-Seidel.log $LOGS/memcheck-Jacobi.log; do mv "$f" "${f%.log}-t2x768.log"; done
save
[ "${CHECKS:-0}" = 1 ] && { echo "(checks: done at $(( $(date +%s) - start )) s)"; exit 0; }
bench rows-t2x7682 $B "$ROWS" 100
bench rows-t2x10242 $A "$ROWS" 100
bench rows-main2 $MAIN "$ROWS" 100
echo "(all done at $(( $(date +%s) - start )) s)"
