#!/usr/bin/env bash
# Run 50, one call (462 s on an H200 in run 50): the batch's shared garment
# and body tables (5ce8c87) against the code before them, and the batch split into
# parts.
#  1. BM_CesiumBatch (1,056 CesiumMan walks, 2 blocks a multiprocessor, both
#     solvers), medians of 3, in four processes taken in turn: the code
#     before (.prebuilt/batch, fe201df's build) and after (.prebuilt/shared,
#     5ce8c87's build), twice each.
#  2. BM_CesiumBatchParts with the new build.
#  3. The new build's whole test_cuda plainly (its batch tests check that
#     pairs 4 and 5 share pairs 0 and 1's tables), beside memcheck of two
#     batch cases.
# Run from the repository root with .prebuilt/batch, .prebuilt/shared and
# .deps carried (shared is build/'s library, test_cuda, test_cuda_backend
# and bench_cuda at 5ce8c87).
# Logs in $OUT.
set -u
R=$(pwd -P) M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run50: $M is not this tree"; exit 1; }
# .prebuilt/batch may be built in a worktree at /tmp/old (fe201df), whose
# binaries name /tmp/old/build/data and /tmp/old/examples/scenes.
[ -e /tmp/old ] || ln -s $M /tmp/old
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
D=/tmp/deps/usr/lib/x86_64-linux-gnu OLD=$R/.prebuilt/batch NEW=$R/.prebuilt/shared
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
bench() {  # LABEL LIBDIR BINARY FILTER
  local start=$(date +%s)
  LD_LIBRARY_PATH=$2:$D timeout 200 "$3" --benchmark_filter="$4" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_out=$OUT/$1.json --benchmark_out_format=json > $OUT/$1.txt 2>&1
  echo "$1: exit $?, $(( $(date +%s) - start )) s"
  grep -E '_median' $OUT/$1.txt | sed -E 's/ +/ /g' | cut -c1-260
}
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:2/'
for round in 1 2; do
  bench old$round $OLD $OLD/bench_cuda "$BATCH"
  bench new$round $NEW $NEW/bench_cuda "$BATCH"
done
bench parts $NEW $NEW/bench_cuda 'BM_CesiumBatchParts'
export LD_LIBRARY_PATH=$NEW:$D
( start=$(date +%s); timeout 200 $NEW/test_cuda > $OUT/test_cuda.log 2>&1
  echo "test_cuda: exit $?, $(( $(date +%s) - start )) s: $(tail -2 $OUT/test_cuda.log | tr '\n' ' ')" ) &
for c in 'cuda: a batch equals single runs, Jacobi, 2 blocks a multiprocessor' \
         'cuda: a batch equals single runs, Gauss-Seidel, 2 blocks a multiprocessor'; do
  ( log=$OUT/memcheck-$(echo "$c" | tr -c 'a-zA-Z0-9' _ | cut -c1-60).log
    timeout 200 compute-sanitizer --tool memcheck --error-exitcode 9 $NEW/test_cuda "${c//,/\\,}" > $log 2>&1
    echo "memcheck ($c): exit $?: $(grep -E 'ERROR SUMMARY' $log | tr '\n' ' ') $(grep -E '^(All tests passed|test cases:)' $log | tail -1)" ) &
done
wait
