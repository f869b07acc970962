#!/usr/bin/env bash
# Run 64, one call (about 200 s), not run yet: two blocks of 1,024 threads
# a multiprocessor (batch-2x1024-threads.patch, "t2x1024": 2,048 threads,
# the most a multiprocessor runs, at 32 registers each) against main's one
# block of 1,024 (64 registers). ptxas (scripts/kernel_registers.sh) spills
# 1,820 / 2,268 bytes (stored / loaded) at 32 registers with Gauss-Seidel,
# 2,304 / 2,980 with Jacobi, against 308 / 456 and 540 / 744 at 64. Two
# 7K skirts' positions (172 KB) fit one multiprocessor's shared memory.
#  1. BM_CesiumBatch at 1,056 pairs, 1 and 2 blocks, both solvers: main,
#     t2x1024 (whose 1-block rows are main's code: a control);
#  2. t2x1024's whole test_cuda and memcheck on its two 2-block batch cases;
#  3. step 1 again, t2x1024 first.
# Carry .prebuilt/main (a484481 or later, from build/), .prebuilt/t2x1024
# (make_prebuilt_patch.sh t2x1024 docs/gpu-2026-12-24c/batch-2x1024-threads.patch)
# and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
[ -e /tmp/t2x1024 ] || ln -s $M /tmp/t2x1024
MAIN=$R/.prebuilt/main NEW=$R/.prebuilt/t2x1024
LOGS=/tmp/run64-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/'
bench rows-main1 $MAIN "$ROWS" 100
bench rows-t2x10241 $NEW "$ROWS" 100
batch_checks $NEW t2x1024 'Gauss-Seidel\, 2' 'Jacobi\, 2'
wait
save
bench rows-t2x10242 $NEW "$ROWS" 100
bench rows-main2 $MAIN "$ROWS" 100
echo "(all done at $(( $(date +%s) - start )) s)"
