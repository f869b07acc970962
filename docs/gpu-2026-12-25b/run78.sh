#!/usr/bin/env bash
# Run 78, one call (about 400 s on a warm card): the frame's first contact
# query answered beside its first iterations (SimParams::first_query_lag;
# "lag", built from the working tree) against the shipped code ("early",
# 8ff069c's library, whose kernels 51088db ships).
#  1. bench: early, then lag (with BM_RumbaFrameFirstQueryLag);
#  2. checks, together: lag's whole test_cuda; memcheck on the
#     CPU-agreement case (leads 0 and 3, lags 0 and 3) and on the batch
#     cases with a lag (pair by pair); racecheck of the batch kernel on the
#     one-block Gauss-Seidel batch case and the small skinned batch (graphs
#     off, as racecheck needs);
#  3. bench again, lag then early.
# Carry .prebuilt/pack (early.tgz, lag.tgz: docs/gpu-2026-12-24g/pack74.sh)
# and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run78-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:[01]/threads:0/'
LAG='BM_RumbaFrameFirstQueryLag/'
bench rows-early1 $R/.prebuilt/early "$ROWS" 120
bench rows-lag1 $R/.prebuilt/lag "$ROWS|$LAG" 240
dir=$R/.prebuilt/lag
export LD_LIBRARY_PATH=$dir:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel)
job test_cuda-lag 200 $dir/test_cuda &
job memcheck-cpu 240 "${MC[@]}" $dir/test_cuda 'cuda: the GPU agrees with the CPU backend' &
for s in 'Gauss-Seidel' 'Jacobi'; do
  job "memcheck-lag-$s" 200 "${MC[@]}" $dir/test_cuda "cuda: a batch with the first query lagging equals single runs ($s)" &
done
job racecheck-Gauss-Seidel 240 "${RC[@]}" $dir/test_cuda "cuda: a batch equals single runs\, Gauss-Seidel\, 1 block*" &
job racecheck-skinned 240 "${RC[@]}" $dir/test_cuda 'cuda: a small skinned batch for racecheck' &
wait
unset LD_LIBRARY_PATH
save
bench rows-lag2 $R/.prebuilt/lag "$ROWS|$LAG" 240
bench rows-early2 $R/.prebuilt/early "$ROWS" 120
echo "(all done at $(( $(date +%s) - start )) s)"
