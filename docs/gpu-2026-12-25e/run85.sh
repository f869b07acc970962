#!/usr/bin/env bash
# Run 85, one call (about 560 s): the batch's counts in one reduction
# (BatchSimulator::counts, Backend::reduce_segments) and the refresh's take
# as a part of a chain ("counts"), against 3f1df68's library ("comb").
#  1. checks, at once: counts' whole test_cuda and test_cuda_backend;
#     memcheck on the Jacobi batch case, the fused-path agreement and the
#     reduce_segments case; racecheck (graphs off; the kernels with shared
#     memory instrumented, the new segment kernel among them) on the skinned
#     racecheck case, both one-block batch cases and reduce_segments.
#  2. benchmarks, one process at a time: the Jacobi frames and the batch,
#     comb then counts then comb; BM_CesiumBatchCounts (counts only).
# Carry .prebuilt/pack (comb.tgz, counts.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
new=$R/.prebuilt/counts base=$R/.prebuilt/comb
elapsed() { echo $(( $(date +%s) - start )); }
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(compute-sanitizer --tool racecheck --error-exitcode 9
    --kernel-name kns=fused_kernel --kernel-name kns=cub --kernel-name kns=for_each_chunks
    --kernel-name kns=reduce_segment)
SEGMENTS='cuda backend: reduce_segments over segments of 0 to 70\,000 elements'
export LD_LIBRARY_PATH=$new:$D
job test_cuda 200 $new/test_cuda &
job test_cuda_backend 120 $new/test_cuda_backend &
job mc-batch-jacobi 240 "${MC[@]}" $new/test_cuda "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
job mc-fused 240 "${MC[@]}" $new/test_cuda 'cuda: the fused and multi-kernel paths agree' &
job mc-segments 120 "${MC[@]}" $new/test_cuda_backend "$SEGMENTS" &
export TRYON_CUDA_GRAPHS=0
job rc-skinned 240 "${RC[@]}" $new/test_cuda 'cuda: a small skinned batch for racecheck' &
job rc-batch-jacobi 300 "${RC[@]}" $new/test_cuda "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
job rc-batch-gs 300 "${RC[@]}" $new/test_cuda "cuda: a batch equals single runs\, Gauss-Seidel\, 1 block*" &
job rc-segments 120 "${RC[@]}" $new/test_cuda_backend "$SEGMENTS" &
wait
unset TRYON_CUDA_GRAPHS LD_LIBRARY_PATH
save
echo "(checks done at $(elapsed) s)"
FRAMES='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/'
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/jacobi:0/'
[ $(elapsed) -lt 330 ] && bench frames-comb-1 $base "$FRAMES" 45
[ $(elapsed) -lt 375 ] && bench frames-counts-1 $new "$FRAMES" 45
[ $(elapsed) -lt 420 ] && { bench counts-reads $new 'BM_CesiumBatchCounts' 60
  grep -E '_median' $LOGS/counts-reads.txt | sed -E 's/ +/ /g'; }
[ $(elapsed) -lt 480 ] && bench batch-counts $new "$BATCH" 50
[ $(elapsed) -lt 530 ] && bench batch-comb $base "$BATCH" 50
echo "(all done at $(elapsed) s)"
