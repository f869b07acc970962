#!/usr/bin/env bash
# Run 82, one call (about 300 s): the batch kernel with the queries in place
# where no lead or lag needs them kept ("hybrid80", the tree after 16e3d65) against
# run 80's two builds ("lag": 198caf7's kernels; "sched": bd51f9d, each
# answer in a stage of its own), the CesiumMan batch rows alone, in the
# order lag, sched, hybrid80, hybrid80, sched, lag; then hybrid80's whole
# test_cuda, memcheck on the batch cases with a lag and the fused-path
# agreement, racecheck of the batch kernel (graphs off) on the one-block
# Gauss-Seidel case and the Jacobi batch with a lag.
# Carry .prebuilt/pack (lag.tgz, sched.tgz, hybrid80.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run82-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_CesiumBatchQuerySchedule/'
OLD='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/'
bench batch-lag1 $R/.prebuilt/lag "$OLD" 60
bench batch-sched1 $R/.prebuilt/sched "$BATCH" 90
bench batch-hybrid-1 $R/.prebuilt/hybrid80 "$BATCH" 90
dir=$R/.prebuilt/hybrid80
export LD_LIBRARY_PATH=$dir:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(env TRYON_CUDA_GRAPHS=0 compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel)
job test_cuda-hybrid80 200 $dir/test_cuda &
for s in 'Gauss-Seidel' 'Jacobi'; do
  job "memcheck-lag-$s" 200 "${MC[@]}" $dir/test_cuda "cuda: a batch with the first query lagging equals single runs ($s)" &
done
job memcheck-fused 200 "${MC[@]}" $dir/test_cuda 'cuda: the fused and multi-kernel paths agree' &
job racecheck-Gauss-Seidel 200 "${RC[@]}" $dir/test_cuda "cuda: a batch equals single runs\, Gauss-Seidel\, 1 block*" &
job racecheck-lag-Jacobi 200 "${RC[@]}" $dir/test_cuda "cuda: a batch with the first query lagging equals single runs (Jacobi)" &
wait
unset LD_LIBRARY_PATH
save
elapsed() { echo $(( $(date +%s) - start )); }
[ $(elapsed) -lt 420 ] && bench batch-hybrid-2 $R/.prebuilt/hybrid80 "$BATCH" 60
[ $(elapsed) -lt 480 ] && bench batch-sched-2 $R/.prebuilt/sched "$BATCH" 60
[ $(elapsed) -lt 530 ] && bench batch-lag2 $R/.prebuilt/lag "$OLD" 50
echo "(all done at $(( $(date +%s) - start )) s)"
