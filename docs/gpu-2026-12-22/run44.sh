#!/usr/bin/env bash
# Run 44, one call (about 350 s): the batched rebuilds (Lbvh::BatchBuild,
# .prebuilt/batch, main at fe201df) and, on top of them, the warp's groups
# of lanes taking their rounds together (.prebuilt/conv, the branch
# converge), against the code before both (.prebuilt/head, 87c0335's library):
#  1. together: both builds' whole test_cuda, batch's test_cuda_backend (conv
#     changes nothing it runs); memcheck
#     of batch on the batch-build and 64-bit sort cases and on a batch
#     against single runs, racecheck of batch on the batch-build case;
#     memcheck of conv on the threads-a-query and brute-force cases;
#  2. alone on the GPU, one process a build, medians of 3: the batches
#     (head, batch), then the single-garment frames, the nearest queries and
#     the LBVH build (head, batch, conv, then conv, batch, head).
# Run from the repository root with .prebuilt/head (bench_cuda and the
# library, make_prebuilt43.sh), .prebuilt/batch (build/'s test_cuda,
# test_cuda_backend, bench_cuda and library), .prebuilt/conv (the same but
# test_cuda_backend) and .deps carried: under the 64 MiB a call carries.
set -u
H=$(pwd -P)/.prebuilt/head A=$(pwd -P)/.prebuilt/batch C=$(pwd -P)/.prebuilt/conv
source docs/gpu-2026-12-22/device_setup.sh
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(compute-sanitizer --tool racecheck --error-exitcode 9)
( export LD_LIBRARY_PATH=$A:$D
  job test_cuda-batch 200 $A/test_cuda '[cuda]' &
  job test_cuda_backend-batch 100 $A/test_cuda_backend &
  job mc-batch-build 200 "${MC[@]}" $A/test_cuda_backend 'cuda backend: trees built as a batch equal trees built one by one' &
  job mc-sort64 100 "${MC[@]}" $A/test_cuda_backend 'cuda backend: 64-bit keys sort stably' &
  job mc-batch-runs 200 "${MC[@]}" $A/test_cuda 'cuda: a batch equals single runs, Gauss-Seidel, 2 blocks a multiprocessor' &
  job rc-batch-build 200 env TRYON_CUDA_GRAPHS=0 "${RC[@]}" $A/test_cuda_backend 'cuda backend: trees built as a batch equal trees built one by one' &
  LD_LIBRARY_PATH=$C:$D job test_cuda-conv 200 $C/test_cuda '[cuda]' &
  LD_LIBRARY_PATH=$C:$D job mc-conv-threads 200 "${MC[@]}" $C/test_cuda 'cuda: results do not depend on the threads a query' &
  LD_LIBRARY_PATH=$C:$D job mc-conv-nearest 200 "${MC[@]}" $C/test_cuda 'cuda: queries equal brute force exactly\, after build and refit' &
  wait )
echo "(tests done at $(( $(date +%s) - start )) s)"
bench() {  # bench DIR LOG LIMIT FILTER: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout $3 $1/bench_cuda --benchmark_filter="$4" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $? at $(( $(date +%s) - start )) s"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/min_time:0.300.manual_time_//; s/iterations:20.manual_time_//; s/manual_time_//; s/ +/ /g'
}
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:0|BM_RumbaBatch/pairs:132/jacobi:0'
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_CudaNearest/points:(7000|100000)/triangles:10000/lanes:(1|8)/|BM_CudaLbvhBuild'
bench $H head_batch 80 "$BATCH"
bench $A batch_batch 80 "$BATCH"
bench $H head1 60 "$ROWS"
bench $A batch1 60 "$ROWS"
bench $C conv1 60 "$ROWS"
bench $C conv2 60 "$ROWS"
bench $A batch2 60 "$ROWS"
bench $H head2 60 "$ROWS"
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
