#!/usr/bin/env bash
# Run 59, one call (about 450 s): two ways of pipelining the fused batch
# kernel's per-vertex stages against main (the colour weights merged at
# 33230fa). A thread of a batch block runs 14 vertices of a 7K garment one
# after another; for TetherCollide and JacobiSubstep (and the chains that
# start with them), BlockExec::for_each issues the next vertex's loads
# before this vertex's run():
#  - pipe (pipelined-loop.patch): all of the next vertex's ahead();
#  - lead (pipelined-lead.patch): only its lead(), the loads that need no
#    other (the candidate's index, the tether), which holds fewer registers.
# ptxas (here, scripts/kernel_registers.sh): at 2 blocks a multiprocessor (64
# registers) both spill more than main (README.md beside this); at 1 block
# none of the three spills.
#  1. BM_CesiumBatch at 1,056 pairs, 1 and 2 blocks a multiprocessor, both
#     solvers, and BM_RumbaBatch, 132 pairs, Gauss-Seidel: main, pipe, lead,
#     one process each;
#  2. each patch's whole test_cuda, and memcheck on its batch cases (pipe:
#     all four; lead: the two at 2 blocks);
#  3. step 1 again, lead, pipe, main;
#  4. main's single-garment target rows (7K skirt, dress, 100K and 1M
#     skirts, both solvers, multi-kernel and, where the bench has them,
#     cluster rows) and the LBVH build of 1M triangles.
# QUICK=1 (about 100 s): the Gauss-Seidel CesiumMan rows of the three, and
# the patches' test_cuda.
# Carry .prebuilt/main (build/ of the checkout), .prebuilt/pipe and
# .prebuilt/lead (the patches' builds in worktrees at /tmp/pipe and
# /tmp/lead, whose binaries name /tmp/NAME/build/data, linked to the tree
# here) and .deps; make_prebuilt59.sh makes them. Without .prebuilt/lead the
# steps run main and pipe alone.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for name in pipe lead; do [ -e /tmp/$name ] || ln -s $M /tmp/$name; done
MAIN=$R/.prebuilt/main
PATCHED=(pipe); [ -d $R/.prebuilt/lead ] && PATCHED+=(lead)
# The device tool brings back only a few files: the logs go into one archive,
# written again after each step, so that a call cut short still has them.
LOGS=/tmp/run59-logs; mkdir -p $LOGS
save() { tar czf $OUT/logs.tgz -C $LOGS .; }
bench() {  # LABEL LIBDIR FILTER LIMIT
  LD_LIBRARY_PATH=$2:$D timeout $4 "$2/bench_cuda" --benchmark_filter="$3" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true > $LOGS/$1.txt 2>&1
  echo "$1: exit $? at $(( $(date +%s) - start )) s"
  grep -E '_median|rror' $LOGS/$1.txt | sed -E 's/iterations:20.manual_time_//; s/ +/ /g' | cut -c1-240
  save
}
BATCH='BM_CesiumBatch/pairs:1056/|BM_RumbaBatch/pairs:132/jacobi:0'
if [ "${QUICK:-0}" = 1 ]; then
  BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:[12]/jacobi:0'
  bench batch-main1 $MAIN "$BATCH" 60
  for name in "${PATCHED[@]}"; do bench batch-${name}1 $R/.prebuilt/$name "$BATCH" 60; done
  for name in "${PATCHED[@]}"; do
    LD_LIBRARY_PATH=$R/.prebuilt/$name:$D job test_cuda-$name 60 $R/.prebuilt/$name/test_cuda &
  done
  wait
  save
  exit 0
fi
bench batch-main1 $MAIN "$BATCH" 100
for name in "${PATCHED[@]}"; do bench batch-${name}1 $R/.prebuilt/$name "$BATCH" 100; done
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
for name in "${PATCHED[@]}"; do
  dir=$R/.prebuilt/$name
  cases=('Gauss-Seidel\, 2' 'Jacobi\, 2'); [ $name = pipe ] && cases+=('Gauss-Seidel\, 1' 'Jacobi\, 1')
  LD_LIBRARY_PATH=$dir:$D job test_cuda-$name 150 $dir/test_cuda &
  # Catch2 reads a comma in a name as "or": escaped.
  for s in "${cases[@]}"; do
    LD_LIBRARY_PATH=$dir:$D job "memcheck-$name-${s%%\\*}-${s##* }" 200 "${MC[@]}" $dir/test_cuda \
      "cuda: a batch equals single runs\, $s block*" &
  done
done
wait
save
# The second round after the checks, so that a short call still has them.
for ((k = ${#PATCHED[@]} - 1; k >= 0; --k)); do
  bench batch-${PATCHED[k]}2 $R/.prebuilt/${PATCHED[k]} "$BATCH" 100
done
bench batch-main2 $MAIN "$BATCH" 100
# The single-garment target rows on both paths (multi-kernel, the
# baseline, and the cluster) and the LBVH build, main only (the patches do
# not touch them): the targets' table on this card.
bench targets-main $MAIN 'BM_RumbaFrame/garment:[0-3]/fused:[01]/jacobi:[01]/threads:0/|BM_CudaLbvhBuild/1000000' 240
echo "(all done at $(( $(date +%s) - start )) s)"
