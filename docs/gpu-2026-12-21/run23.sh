#!/usr/bin/env bash
# Run 23, one call (about 200 s), the shipped code (.prebuilt/faces):
#  1. alone on the GPU: the 2M-vertex skirt's frame (bench_cuda, Jacobi,
#     multi-kernel), the row run 22 left out;
#  2. cluster_probe_local (built from cluster_probe_local.cu: a cluster
#     kernel with a call stack and local memory, and with "heavy" 128
#     registers a thread and spills, as the library's cluster kernel has)
#     plainly and under racecheck, at 16 and 1 blocks;
#  3. alone again: ncu's time of every kernel of 5 stepped frames of the
#     Rumba dress with Jacobi on the multi-kernel path (tryon-drape), summed
#     by stage (scripts/ncu_table.py).
# The logs come back as logs.tgz. Run from the repository root with
# .prebuilt and .deps carried.
set -u
R=$(pwd -P) P=$(pwd -P)/.prebuilt F=$(pwd -P)/.prebuilt/faces M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run23: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
export LD_LIBRARY_PATH=$F:$D
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
timeout 150 $F/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:5/fused:0/jacobi:1/threads:0/' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/bench-2m.txt 2>&1
echo "bench 2M: exit $?"
grep -E "median|rror" $LOGS/bench-2m.txt | sed -E 's/min_time:0.300.manual_time_//; s/ +/ /g'
echo "(2M done at $(( $(date +%s) - start )) s)"
job() {  # job LOG SECONDS COMMAND...: one process, its verdict
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|Internal Sanitizer|values wrong|cluster of|rror' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
RC=(compute-sanitizer --tool racecheck --error-exitcode 9)
for mode in "" heavy; do
  job local${mode:+-$mode}-16 60 $P/cluster_probe_local 16 $mode &
  job local${mode:+-$mode}-race-16 120 "${RC[@]}" $P/cluster_probe_local 16 $mode &
  job local${mode:+-$mode}-race-1 120 "${RC[@]}" $P/cluster_probe_local 1 $mode &
done
wait
echo "(probes done at $(( $(date +%s) - start )) s)"
TRYON_CUDA_GRAPHS=0 timeout 150 ncu --clock-control none --cache-control none --metrics gpu__time_duration.sum \
  --csv --print-units base $F/tryon-drape --scene $M/examples/scenes/rumba_dress.json --backend cuda \
  --frame-path multi_kernel --solver jacobi --frames 6 --no-frames --out /tmp/out-profile > $LOGS/ncu_jacobi.csv 2>&1
echo "ncu: exit $?"
python3 $M/scripts/ncu_table.py $LOGS/ncu_jacobi.csv 5 | tee $LOGS/ncu_jacobi.txt | head -40
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
echo "(all done at $(( $(date +%s) - start )) s)"
