#!/usr/bin/env bash
# Run 29, one call (at most about 590 s): the contact candidates' queries by a
# group of lanes (tryon::cuda::set_query_lanes) against one thread a
# query, with this tree's build (.prebuilt/lanes, made by make_prebuilt29.sh)
# and the shipped code before it (.prebuilt/base, b302452's bench_cuda):
#  1. alone on the GPU, 3 repetitions of each row: BM_RumbaFrameQueryLanes
#     (7K skirt and dress, both solvers, 1 to 32 lanes; 100K and 1M skirts
#     with Jacobi, 1 and 8 lanes) and BM_CudaNearest (1, 8 and 32 lanes);
#  2. together: the whole test_cuda and test_cuda_backend, and memcheck and
#     racecheck on the lanes' cases (their new kernel), one process each;
#  3. alone again: the target rows of both builds (7K skirt, dress, batches).
# Run from the repository root with .prebuilt/lanes, .prebuilt/base and
# .deps carried. BENCH=0 leaves step 1 out.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lanes B=$(pwd -P)/.prebuilt/base M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run29: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
# The base build names its data under its worktree: the same files.
mkdir -p $M/.base/build && ln -sfn $M/build/data $M/.base/build/data && ln -sfn $M/examples $M/.base/examples
LOGS=$OUT/logs; mkdir -p $LOGS
bench() {  # bench DIR LOG FILTER: medians of 3
  LD_LIBRARY_PATH=$1:$D timeout ${BENCH_LIMIT:-200} $1/bench_cuda --benchmark_filter="$3" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$2.txt 2>&1
  echo "$2: exit $?"
  grep -E "median|rror" $LOGS/$2.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
}
if [ "${BENCH:-1}" != 0 ]; then
  BENCH_LIMIT=230 bench $N lanes 'BM_RumbaFrameQueryLanes|BM_CudaNearest'
  echo "(lanes rows done at $(( $(date +%s) - start )) s)"
fi
export LD_LIBRARY_PATH=$N:$D
job() {  # job LOG SECONDS COMMAND...: one process, its verdict
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|^All tests passed|^test cases:|FAILED' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
job test_cuda ${PLAIN_LIMIT:-170} $N/test_cuda &
job test_cuda_backend 100 $N/test_cuda_backend &
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
job mc-lanes 170 "${MC[@]}" $N/test_cuda 'cuda: results do not depend on the threads a query' &
job mc-nearest 170 "${MC[@]}" $N/test_cuda 'cuda: queries equal brute force exactly, after build and refit' &
job rc-lanes 170 compute-sanitizer --tool racecheck --error-exitcode 9 $N/test_cuda 'cuda: results do not depend on the threads a query' &
wait
echo "(tests done at $(( $(date +%s) - start )) s)"
if [ "${BENCH:-1}" != 0 ]; then
  TARGETS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_CesiumBatch/pairs:1056|BM_RumbaBatch/pairs:132/jacobi:0'
  BENCH_LIMIT=80 bench $N new "$TARGETS"
  BENCH_LIMIT=80 bench $B base "$TARGETS"
fi
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
