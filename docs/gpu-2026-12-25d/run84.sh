#!/usr/bin/env bash
# Run 84, one short call (about 220 s): the merged library (3f1df68: the
# gather's sixteen entries in the per-element kernels and the counts out
# of the frame, "comb") checked as one build. Its whole test_cuda, beside
# memcheck on the batch case and the fused-path agreement; then, where the
# time allows, its Jacobi rows against base's.
# Carry .prebuilt/pack (base.tgz, comb.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run84-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
dir=$R/.prebuilt/comb
export LD_LIBRARY_PATH=$dir:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
job test_cuda-comb 200 $dir/test_cuda &
job memcheck-comb-batch 200 "${MC[@]}" $dir/test_cuda "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
job memcheck-comb-fused 200 "${MC[@]}" $dir/test_cuda 'cuda: the fused and multi-kernel paths agree' &
wait
unset LD_LIBRARY_PATH
save
elapsed() { echo $(( $(date +%s) - start )); }
ROWS='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/'
[ $(elapsed) -lt 200 ] && bench comb-1 $dir "$ROWS" 40
[ $(elapsed) -lt 240 ] && bench base-1 $R/.prebuilt/base "$ROWS" 40
echo "(all done at $(elapsed) s)"
