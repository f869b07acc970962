#!/usr/bin/env bash
# Run 22, one call (about 400 s): every target of the GPU issue measured in
# one run on one card, with the shipped code (.prebuilt/faces, made by
# make_prebuilt20.sh), and two probes of the cluster path's racecheck
# failure:
#  1. alone on the GPU: bench_cuda's target rows (7K skirt, dress, 100K,
#     1M and 2M skirts, each on both paths and with both solvers where the
#     benchmark has them; both batches; the 1M LBVH build and refit),
#     3 repetitions each;
#  2. then, together: cluster_probe_local (a cluster kernel with local
#     memory and a call stack, built from cluster_probe_local.cu) plainly
#     and under racecheck; the small fused case under racecheck with and
#     without stack_limit_shim.so (a larger stack a thread), and plainly
#     with it.
# The logs come back as logs.tgz. Run from the repository root with
# .prebuilt and .deps carried. BENCH=0 leaves step 1 out.
set -u
R=$(pwd -P) P=$(pwd -P)/.prebuilt F=$(pwd -P)/.prebuilt/faces M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run22: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
export LD_LIBRARY_PATH=$F:$D
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
if [ "${BENCH:-1}" != 0 ]; then
  ROWS='BM_RumbaFrame/garment:[0-4]/fused:[01]/jacobi:[01]/threads:0/|BM_RumbaBatch/|BM_CesiumBatch/|BM_CudaLbvhBuild/1000000|BM_CudaLbvhRefit/1000000'
  timeout ${BENCH_LIMIT:-300} $F/bench_cuda --benchmark_filter="$ROWS" \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/bench.txt 2>&1
  echo "bench: exit $?"
  grep -E "median|rror" $LOGS/bench.txt | sed -E 's/min_time:0.300.manual_time_//; s/manual_time_//; s/ +/ /g'
  echo "(benchmarks done at $(( $(date +%s) - start )) s)"
fi
job() {  # job LOG SECONDS COMMAND...: one process, its verdict
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|Internal Sanitizer|^All tests passed|^test cases:|values wrong|stack_limit_shim|cluster of' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
SMALL='cuda: a small fused single garment for racecheck'
RC=(compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel --kernel-name kns=cub)
export TRYON_CUDA_GRAPHS=0
job local-16 60 $P/cluster_probe_local 16 &
job local-race-16 120 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_local 16 &
job local-race-1 120 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_local 1 &
job race-small 150 "${RC[@]}" $F/test_cuda "$SMALL" &
# The shim goes to test_cuda alone (through env), not to the tool.
job race-small-stack 150 "${RC[@]}" --target-processes all env LD_PRELOAD=$P/stack_limit_shim.so TRYON_PROBE_STACK=8192 $F/test_cuda "$SMALL" &
job plain-small-stack 60 env LD_PRELOAD=$P/stack_limit_shim.so TRYON_PROBE_STACK=8192 $F/test_cuda "$SMALL" &
wait
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
echo "(all done at $(( $(date +%s) - start )) s)"
