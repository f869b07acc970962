#!/usr/bin/env bash
# Run 31, one call (about 240 s): the automatic query lanes (tryon::cuda::
# set_query_lanes(0), the default: 8 or 4 lanes for a small garment's
# queries, 1 for a large one's), this tree's build (.prebuilt/lanes):
#  1. alone on the GPU, 3 repetitions each, in one process: BM_RumbaFrame
#     (automatic) beside BM_RumbaFrameQueryLanes at 1 lane, for the 7K
#     skirt and the dress with both solvers, the 100K and 1M skirts with
#     Jacobi;
#  2. together: the whole test_cuda and test_cuda_backend, and memcheck on
#     the lanes' case, one process each.
# Run from the repository root with .prebuilt/lanes and .deps carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lanes M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run31: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[23]/fused:0/jacobi:1/threads:0/'
ROWS+='|BM_RumbaFrameQueryLanes/garment:[01]/jacobi:[01]/lanes:1/|BM_RumbaFrameQueryLanes/garment:[23]/jacobi:1/lanes:1/'
timeout 200 $N/bench_cuda --benchmark_filter="$ROWS" --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true > $LOGS/frames.txt 2>&1
echo "frames: exit $?"
grep -E "median|rror" $LOGS/frames.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
echo "(frames done at $(( $(date +%s) - start )) s)"
job() {  # job LOG SECONDS COMMAND...: one process, its verdict
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|^All tests passed|^test cases:|FAILED|No test' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
job test_cuda 170 $N/test_cuda &
job test_cuda_backend 100 $N/test_cuda_backend &
job mc-lanes 170 compute-sanitizer --tool memcheck --error-exitcode 9 $N/test_cuda 'cuda: results do not depend on the threads a query' &
wait
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
