#!/usr/bin/env bash
# Run 30, one call (about 300 s), after run 29 ran out of its time on
# BM_CudaNearest (now 100 iterations a row) before the frames by lanes:
#  1. alone on the GPU, 3 repetitions of each row: BM_RumbaFrameQueryLanes
#     (7K skirt and dress, both solvers, 1 to 32 lanes; 100K and 1M skirts
#     with Jacobi, 1 and 8 lanes), then BM_CudaNearest;
#  2. memcheck on the nearest-query case at every lane count (run 29's
#     filter held a comma, which Catch reads as two names).
# Run from the repository root with .prebuilt/lanes and .deps carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lanes M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run30: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
bench() {  # bench LOG LIMIT FILTER: medians of 3
  timeout $2 $N/bench_cuda --benchmark_filter="$3" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/$1.txt 2>&1
  echo "$1: exit $?"
  grep -E "median|rror" $LOGS/$1.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
}
bench frames 220 'BM_RumbaFrameQueryLanes'
echo "(frames done at $(( $(date +%s) - start )) s)"
bench nearest 60 'BM_CudaNearest'
timeout 120 compute-sanitizer --tool memcheck --error-exitcode 9 $N/test_cuda 'cuda: queries equal brute force exactly*' > $LOGS/mc-nearest.log 2>&1
echo "mc-nearest|exit $?|$(grep -E 'SUMMARY|^All tests passed|FAILED|No test' $LOGS/mc-nearest.log | tr '\n' ' ')"
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
