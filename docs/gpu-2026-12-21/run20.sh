#!/usr/bin/env bash
# Run 20, one call (about 250 s): SimParams::face_collisions on the GPU,
# from binaries built off the device and carried in .prebuilt/faces
# (make_prebuilt20.sh):
#  1. alone on the GPU, the shipped build (.prebuilt) and this one in turn,
#     twice: BM_RumbaFrame's 7K-skirt and dress rows (multi-kernel, both
#     solvers) and the 132-pair Rumba batch, and this build's
#     BM_RumbaFrameFaceCollisions, 3 repetitions each;
#  2. together: the whole test_cuda and test_cuda_backend; memcheck of the
#     face-collision cases (single and batch), racecheck of the single one.
# The logs come back as logs.tgz. ROUNDS=0 leaves the benchmarks out.
# Run from the repository root with .prebuilt and .deps carried.
set -u
R=$(pwd -P) F=$(pwd -P)/.prebuilt/faces M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run20: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
export LD_LIBRARY_PATH=$F:$D
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake || exit 1
LOGS=$OUT/logs; mkdir -p $LOGS
# Head (the shipped build, .prebuilt) and faces in turn, twice: the face
# collisions' cost, and whether the new code costs anything with them off.
ROWS='BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/|BM_RumbaBatch/pairs:132/jacobi:0'
for round in $(seq ${ROUNDS:-2}); do
  for v in head faces; do
    case $v in
      head) lib=$R/.prebuilt filter=$ROWS ;;
      faces) lib=$F filter="$ROWS|BM_RumbaFrameFaceCollisions/" ;;
    esac
    LD_LIBRARY_PATH=$lib:$D timeout 120 $lib/bench_cuda --benchmark_filter="$filter" \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > $LOGS/bench-$v-$round.txt 2>&1
    echo "$v round $round: exit $?"
    grep -E "median|rror" $LOGS/bench-$v-$round.txt | sed -E 's/min_time:0.300.manual_time_//; s/ +/ /g'
  done
done
echo "(benchmarks done at $(( $(date +%s) - start )) s)"
job() {  # job LOG SECONDS COMMAND...: one process, its verdict
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|Internal Sanitizer|^All tests passed|^test cases:|largest CPU-GPU' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
FACES='cuda: face collisions agree with the CPU'
BATCH_GS='cuda: a batch with face collisions equals single runs (Gauss-Seidel)'
BATCH_J='cuda: a batch with face collisions equals single runs (Jacobi)'
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
RC=(compute-sanitizer --tool racecheck --error-exitcode 9)
export TRYON_CUDA_GRAPHS=0
(
  job plain 200 $F/test_cuda --durations yes
  job backend 60 $F/test_cuda_backend
) &
job mem-faces 200 "${MC[@]}" $F/test_cuda "$FACES" &
job race-faces 200 "${RC[@]}" $F/test_cuda "$FACES" &
job mem-batch-gs 200 "${MC[@]}" $F/test_cuda "$BATCH_GS" &
job mem-batch-j 200 "${MC[@]}" $F/test_cuda "$BATCH_J" &
wait
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
echo "(all done at $(( $(date +%s) - start )) s)"
