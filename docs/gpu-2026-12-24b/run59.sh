#!/usr/bin/env bash
# Run 59, one call (about 400 s): the pipelined per-element loop of the
# fused batch kernel (BlockExec::for_each issues the next vertex's
# ahead() loads before this vertex's run(), for the stages that split so:
# TetherCollide and JacobiSubstep and the chains that start with them)
# against main (the colour weights merged at 33230fa):
#  1. BM_CesiumBatch at 1,056 pairs, 1 and 2 blocks a multiprocessor, both
#     solvers, and BM_RumbaBatch, 132 pairs, Gauss-Seidel: main, then pipe,
#     one process each;
#  2. pipe's whole test_cuda, and memcheck on its four batch cases;
#  3. step 1 again, pipe then main;
#  4. main's single-garment target rows (7K skirt, dress, 100K and 1M
#     skirts, both solvers, multi-kernel and, where the bench has them,
#     cluster rows) and the LBVH build of 1M triangles.
# QUICK=1: see below.
# ptxas (scripts/kernel_registers.sh, here): at 2 blocks a multiprocessor
# (64 registers) the pipe's batch kernels spill more than twice the bytes
# main's do; at 1 block they do not spill.
# The change is pipelined-loop.patch. Carry .prebuilt/main (build/ of the
# checkout), .prebuilt/pipe (the patch's build in a worktree at /tmp/pipe,
# whose binaries name /tmp/pipe/build/data, linked to the tree here) and
# .deps; make_prebuilt59.sh makes them.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
[ -e /tmp/pipe ] || ln -s $M /tmp/pipe
MAIN=$R/.prebuilt/main NEW=$R/.prebuilt/pipe
L=$LOGS
bench() {  # LABEL LIBDIR FILTER LIMIT
  LD_LIBRARY_PATH=$2:$D timeout $4 "$2/bench_cuda" --benchmark_filter="$3" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true > $L/$1.txt 2>&1
  echo "$1: exit $? at $(( $(date +%s) - start )) s"
  grep -E '_median|rror' $L/$1.txt | sed -E 's/iterations:20.manual_time_//; s/ +/ /g' | cut -c1-240
}
BATCH='BM_CesiumBatch/pairs:1056/|BM_RumbaBatch/pairs:132/jacobi:0'
if [ "${QUICK:-0}" = 1 ]; then  # about 80 s: the Gauss-Seidel CesiumMan rows, then pipe's test_cuda
  BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:[12]/jacobi:0'
  bench batch-main1 $MAIN "$BATCH" 60
  bench batch-pipe1 $NEW "$BATCH" 60
  LD_LIBRARY_PATH=$NEW:$D job test_cuda-pipe 60 $NEW/test_cuda
  exit 0
fi
bench batch-main1 $MAIN "$BATCH" 100
bench batch-pipe1 $NEW "$BATCH" 100
export LD_LIBRARY_PATH=$NEW:$D
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
job test_cuda-pipe 150 $NEW/test_cuda &
# Catch2 reads a comma in a name as "or": escaped.
for s in 'Gauss-Seidel\, 1' 'Gauss-Seidel\, 2' 'Jacobi\, 1' 'Jacobi\, 2'; do
  job "memcheck-${s%%\\*}-${s##* }" 150 "${MC[@]}" $NEW/test_cuda "cuda: a batch equals single runs\, $s block*" &
done
wait
# The second round after the checks, so that a short call still has them.
bench batch-pipe2 $NEW "$BATCH" 100
bench batch-main2 $MAIN "$BATCH" 100
# The single-garment target rows on both paths (multi-kernel, the
# baseline, and the cluster) and the LBVH build, main only (the
# patch does not touch them): the targets' table on this card.
bench targets-main $MAIN 'BM_RumbaFrame/garment:[0-3]/fused:[01]/jacobi:[01]/threads:0/|BM_CudaLbvhBuild/1000000' 240
echo "(all done at $(( $(date +%s) - start )) s)"
