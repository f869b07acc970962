#!/usr/bin/env bash
# Run 32, one call (about 200 s), this tree's build (.prebuilt/lanes):
#  1. ncu's time of every kernel of BM_RumbaFrame's Jacobi frames (7K skirt,
#     dress) with the automatic query lanes, and of BM_RumbaFrameQueryLanes'
#     at 1 lane, graphs off, one process each, summed by stage
#     (scripts/ncu_table.py, per frame by the FeaturePoints launches);
#  2. cluster_probe_exec (docs/gpu-2026-12-21/cluster_probe_exec.cu: the
#     library's ClusterExec running its Fill) plainly at 16 blocks and
#     under racecheck at 16 and 1.
# Run from the repository root with .prebuilt/lanes,
# .prebuilt/cluster_probe_exec and .deps carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lanes P=$(pwd -P)/.prebuilt M=/work/main
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run32: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
profile() {  # profile NAME BENCHMARK
  TRYON_CUDA_GRAPHS=0 timeout 120 $NCU --clock-control none --cache-control none --metrics gpu__time_duration.sum \
    --csv --print-units base $N/bench_cuda --benchmark_filter="$2" --benchmark_min_time=0.05 > $LOGS/$1.csv 2>&1
  echo "$1: exit $?"
  python3 $M/scripts/ncu_table.py $LOGS/$1.csv FeaturePoints > $LOGS/$1.txt 2>&1
  head -12 $LOGS/$1.txt; grep total $LOGS/$1.txt
  gzip $LOGS/$1.csv
}
profile ncu_7k_auto 'BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
profile ncu_7k_one 'BM_RumbaFrameQueryLanes/garment:0/jacobi:1/lanes:1/'
profile ncu_dress_auto 'BM_RumbaFrame/garment:1/fused:0/jacobi:1/threads:0/'
profile ncu_dress_one 'BM_RumbaFrameQueryLanes/garment:1/jacobi:1/lanes:1/'
echo "(profiles done at $(( $(date +%s) - start )) s)"
probe() {  # probe LOG COMMAND...
  local log=$1; shift
  timeout 60 "$@" > $LOGS/$log.log 2>&1
  echo "$log|exit $?|$(grep -E 'SUMMARY|Internal Sanitizer|values wrong|rror|cluster' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
probe exec-16 $P/cluster_probe_exec 16 &
probe exec-race-16 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_exec 16 &
probe exec-race-1 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_exec 1 &
wait
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
