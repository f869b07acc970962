#!/usr/bin/env bash
# Run 77, one call (about 330 s on a warm card): run 76 again on the
# version that leaves the refreshes started early out of the fused kernels
# ("early", built from the working tree after 151dbba: the fused kernels'
# registers and spills are again b30e4bb's, by scripts/kernel_registers.sh)
# against the shipped code ("reach", b30e4bb's library).
#  1. bench: as run 76, reach then early (with BM_RumbaFrameRefreshLead);
#  2. checks, together: early's whole test_cuda; memcheck on the
#     CPU-agreement case (leads 0 and 3) and on the batch cases with a lead
#     (pair by pair); racecheck of the batch kernel on the one-block batch
#     cases and on the small skinned batch (graphs off, as racecheck needs);
#  3. bench again, early then reach.
# Carry .prebuilt/pack (reach.tgz, early.tgz: docs/gpu-2026-12-24g/pack74.sh)
# and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
[ -e /tmp/reach ] || ln -s $M /tmp/reach
LOGS=/tmp/run77-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:[01]/threads:0/'
LEAD='BM_RumbaFrameRefreshLead/'
bench rows-reach1 $R/.prebuilt/reach "$ROWS" 120
bench rows-early1 $R/.prebuilt/early "$ROWS|$LEAD" 200
dir=$R/.prebuilt/early
export LD_LIBRARY_PATH=$dir:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel)
job test_cuda-early 200 $dir/test_cuda &
job memcheck-cpu 200 "${MC[@]}" $dir/test_cuda 'cuda: the GPU agrees with the CPU backend' &
for s in 'Gauss-Seidel' 'Jacobi'; do
  job "memcheck-lead-$s" 200 "${MC[@]}" $dir/test_cuda "cuda: a batch with refreshes started early equals single runs ($s)" &
  job "racecheck-$s" 240 "${RC[@]}" $dir/test_cuda "cuda: a batch equals single runs\, $s\, 1 block*" &
done
job racecheck-skinned 240 "${RC[@]}" $dir/test_cuda 'cuda: a small skinned batch for racecheck' &
wait
unset LD_LIBRARY_PATH
save
bench rows-early2 $R/.prebuilt/early "$ROWS|$LEAD" 200
bench rows-reach2 $R/.prebuilt/reach "$ROWS" 120
echo "(all done at $(( $(date +%s) - start )) s)"
