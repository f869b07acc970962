#!/usr/bin/env bash
# Run 92, one short call (about 200 s): g16's whole test_cuda and racecheck
# of its one-block Jacobi batch (graphs off, fused_kernel instrumented);
# then the cluster path's Jacobi frames in the other order (base, g16) and
# the Jacobi batch once more (g16, base).
# Carry .prebuilt/pack (base.tgz, g16.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
P=$R/.prebuilt
elapsed() { echo $(( $(date +%s) - start )); }
LD_LIBRARY_PATH=$P/g16:$D job test_cuda-g16 200 $P/g16/test_cuda &
LD_LIBRARY_PATH=$P/g16:$D TRYON_CUDA_GRAPHS=0 job rc-batch-jacobi-g16 300 \
  compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel \
  $P/g16/test_cuda "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
wait
save
CLUSTER='BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/'
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/jacobi:1/'
bench cluster-base-2 $P/base "$CLUSTER" 60
bench cluster-g16-2 $P/g16 "$CLUSTER" 60
bench batch-g16-3 $P/g16 "$BATCH" 50
bench batch-base-3 $P/base "$BATCH" 50
echo "(all done at $(elapsed) s)"
