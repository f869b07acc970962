#!/usr/bin/env bash
# Run 80, one call (about 450 s on a warm card): the fused kernels running
# the refreshes started early and the lagging first query in one sequence,
# and the solver's lead and lag as the defaults ("sched", built from the
# working tree at 8ddf0ca), against the code before ("lag", 4826140's
# library, whose kernels 198caf7 ships; defaults lead 0, lag 0).
#  1. bench: lag, then sched (sched adds BM_CesiumBatchQuerySchedule and
#     the single garments' rows of BM_RumbaFrameFirstQueryLag at the
#     solver's lead and lag and at 0 and 0);
#  2. checks, together: sched's whole test_cuda; memcheck on the batch
#     cases with a lead and a lag (now on the fused kernel), the lag-1
#     case and the fused-path agreement (the cluster); racecheck of the
#     batch kernel (graphs off) on the one-block Gauss-Seidel case (the
#     solver's lead and lag) and the Jacobi batch with a lag;
#  3. bench again, sched then lag.
# Carry .prebuilt/pack (lag.tgz, sched.tgz: docs/gpu-2026-12-24g/pack74.sh)
# and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run80-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:[01]/threads:0/'
NEW='BM_CesiumBatchQuerySchedule/|BM_RumbaFrameFirstQueryLag/garment:[01]/jacobi:0/lead:0/lag:[01]/|BM_RumbaFrameFirstQueryLag/garment:[01]/jacobi:1/lead:0/lag:[08]/'
bench rows-lag1 $R/.prebuilt/lag "$ROWS" 100
bench rows-sched1 $R/.prebuilt/sched "$ROWS|$NEW" 150
dir=$R/.prebuilt/sched
export LD_LIBRARY_PATH=$dir:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel)
job test_cuda-sched 220 $dir/test_cuda &
for s in 'Gauss-Seidel' 'Jacobi'; do
  job "memcheck-lag-$s" 220 "${MC[@]}" $dir/test_cuda "cuda: a batch with the first query lagging equals single runs ($s)" &
done
job memcheck-lag1 200 "${MC[@]}" $dir/test_cuda 'cuda: the first query lagging 1 gives the frames of 0' &
job memcheck-fused 220 "${MC[@]}" $dir/test_cuda 'cuda: the fused and multi-kernel paths agree' &
job racecheck-Gauss-Seidel 220 "${RC[@]}" $dir/test_cuda "cuda: a batch equals single runs\, Gauss-Seidel\, 1 block*" &
job racecheck-lag-Jacobi 220 "${RC[@]}" $dir/test_cuda "cuda: a batch with the first query lagging equals single runs (Jacobi)" &
wait
unset LD_LIBRARY_PATH
save
# The second round only where the call's 600 s leave room for it.
elapsed() { echo $(( $(date +%s) - start )); }
[ $(elapsed) -lt 370 ] && bench rows-sched2 $R/.prebuilt/sched "$ROWS|$NEW" 120
[ $(elapsed) -lt 470 ] && bench rows-lag2 $R/.prebuilt/lag "$ROWS" 90
echo "(all done at $(( $(date +%s) - start )) s)"
