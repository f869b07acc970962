#!/usr/bin/env bash
# Run 28, one call (about 250 s): the Jacobi gather reading its steps at its
# own entries (pass 1 writes each constraint's step at each of its
# vertices' entries; .prebuilt/slots) against the shipped code
# (.prebuilt/faces), alone on the GPU, in turn, twice: the Jacobi frames
# (7K skirt, dress, 100K skirt) and the 1,056-pair CesiumMan batch with
# Jacobi; then the new build's whole test_cuda and test_cuda_backend, and
# memcheck of its CPU-against-GPU case.
# ROWS narrows the benchmarks, MEMCHECK=0 leaves the memcheck out.
# Run from the repository root with .prebuilt/faces, .prebuilt/slots and
# .deps carried.
set -u
R=$(pwd -P) M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run28: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
ROWS=${ROWS:-'BM_RumbaFrame/garment:[012]/fused:0/jacobi:1/threads:0/|BM_CesiumBatch/pairs:1056/blocks_per_sm:2/jacobi:1'}
for round in $(seq ${ROUNDS:-2}); do
  for v in faces slots; do
    lib=$R/.prebuilt/$v
    LD_LIBRARY_PATH=$lib:$D timeout 120 $lib/bench_cuda --benchmark_filter="$ROWS" \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/bench-$v-$round.txt 2>&1
    echo "$v round $round: exit $?"
    grep -E "median|rror" $LOGS/bench-$v-$round.txt | sed -E 's/min_time:0.300.manual_time_//; s/ +/ /g'
  done
done
echo "(benchmarks done at $(( $(date +%s) - start )) s)"
S=$R/.prebuilt/slots
export LD_LIBRARY_PATH=$S:$D
job() {  # job LOG SECONDS COMMAND...
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  echo "$log|exit $?|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|^All tests passed|^test cases:|largest CPU-GPU' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
job plain 200 $S/test_cuda &
job backend 60 $S/test_cuda_backend &
[ "${MEMCHECK:-1}" = 0 ] || TRYON_CUDA_GRAPHS=1 job mem-agree 150 compute-sanitizer --tool memcheck --error-exitcode 9 $S/test_cuda 'cuda: the GPU agrees with the CPU backend' &
wait
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
echo "(all done at $(( $(date +%s) - start )) s)"
