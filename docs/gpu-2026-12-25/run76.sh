#!/usr/bin/env bash
# Run 76, one call (about 350 s on a warm card): the contact refreshes
# started early (SimParams::refresh_lead; "early") against the shipped
# code before it ("reach", b30e4bb's library).
#  1. bench: the CesiumMan batch at 1,056 pairs (one block a
#     multiprocessor, both solvers) and the multi-kernel frames of the 7K
#     skirt, the dress and the 100K skirt (both solvers), reach then
#     early; early also runs BM_RumbaFrameRefreshLead (leads 0 to 4, one
#     process);
#  2. checks, together: early's whole test_cuda; memcheck on the
#     CPU-agreement case (leads 0 and 3: the queries on a second stream)
#     and on the batch cases with a lead; racecheck of the batch kernel on
#     those (graphs off, as racecheck needs);
#  3. bench again, early then reach.
# Builds: .prebuilt/reach from make_prebuilt_patch.sh reach none b30e4bb
# (last session), .prebuilt/early copied from build/ (test_cuda, bench_cuda,
# libtryon_cuda.so); both packed by docs/gpu-2026-12-24g/pack74.sh. Carry
# .prebuilt/pack and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
[ -e /tmp/reach ] || ln -s $M /tmp/reach
LOGS=/tmp/run76-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:[01]/threads:0/'
LEAD='BM_RumbaFrameRefreshLead/'
bench rows-reach1 $R/.prebuilt/reach "$ROWS" 120
bench rows-early1 $R/.prebuilt/early "$ROWS|$LEAD" 200
dir=$R/.prebuilt/early
export LD_LIBRARY_PATH=$dir:$D
job test_cuda-early 200 $dir/test_cuda &
job memcheck-cpu 200 compute-sanitizer --tool memcheck --error-exitcode 9 $dir/test_cuda 'cuda: the GPU agrees with the CPU backend' &
for s in 'Gauss-Seidel' 'Jacobi'; do
  job "memcheck-lead-$s" 200 compute-sanitizer --tool memcheck --error-exitcode 9 \
    $dir/test_cuda "cuda: a batch with refreshes started early equals single runs ($s)" &
  job "racecheck-lead-$s" 240 env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 \
    --kernel-name kns=fused_kernel $dir/test_cuda "cuda: a batch with refreshes started early equals single runs ($s)" &
done
wait
unset LD_LIBRARY_PATH
save
bench rows-early2 $R/.prebuilt/early "$ROWS|$LEAD" 200
bench rows-reach2 $R/.prebuilt/reach "$ROWS" 120
echo "(all done at $(( $(date +%s) - start )) s)"
