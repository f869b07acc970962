#!/usr/bin/env bash
# Run 73, one call (about 300 s on a warm card): the collision's confirmed
# contact ("confirm": where the walk ends inside, a query of the S-BVH
# decides) against HEAD before it ("restrict", 2ccbfcb's library).
#  1. bench: the CesiumMan batch at 1,056 pairs (one block a
#     multiprocessor, both solvers), the multi-kernel frames of the four
#     garments (both solvers) and the cluster path's 7K skirt and dress
#     (Jacobi), restrict then confirm;
#  2. checks, together: confirm's whole test_cuda, memcheck on its one-block
#     batch cases, and racecheck of its batch kernel on the same cases
#     (graphs off, as racecheck needs);
#  3. bench again, confirm then restrict.
# Builds: docs/gpu-2026-12-24c/make_prebuilt_patch.sh NAME PATCH. Carry
# .prebuilt/restrict, .prebuilt/confirm and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for b in restrict confirm; do [ -e /tmp/$b ] || ln -s $M /tmp/$b; done
LOGS=/tmp/run73-logs; [ "${MINI:-0}" = 0 ] || LOGS=$OUT/run73  # MINI: logs straight to $OUT, should the call be cut
mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-3]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/'
# MINI=1 (with SHORT=1, for about 200 s of device time): the batch and the
# 7K skirt's and the dress's multi-kernel and cluster frames with Jacobi.
[ "${MINI:-0}" = 0 ] || ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[01]/fused:[01]/jacobi:1/threads:0/'
bench rows-restrict1 $R/.prebuilt/restrict "$ROWS" 120
bench rows-confirm1 $R/.prebuilt/confirm "$ROWS" 120
dir=$R/.prebuilt/confirm
batch_checks $dir confirm 'Gauss-Seidel\, 1' 'Jacobi\, 1'
for s in 'Gauss-Seidel\, 1' 'Jacobi\, 1'; do
  LD_LIBRARY_PATH=$dir:$D job "racecheck-${s%%\\*}" ${CHECK_S:-240} env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck \
    --error-exitcode 9 --kernel-name kns=fused_kernel $dir/test_cuda "cuda: a batch equals single runs\, $s block*" &
done
wait
save
if [ "${SHORT:-0}" = 0 ]; then  # SHORT=1: one round of benches, for a call with little device time
  bench rows-confirm2 $R/.prebuilt/confirm "$ROWS" 120
  bench rows-restrict2 $R/.prebuilt/restrict "$ROWS" 120
fi
echo "(all done at $(( $(date +%s) - start )) s)"
