#!/usr/bin/env bash
# Run 19, one call (about 540 s): the contact walk loading its next
# triangle's record again (the batch kernel spilled less, ptxas -v) in
# .prebuilt/new, against the shipped code (.prebuilt) and f77e5aa
# (.prebuilt/base):
#  1. the benchmarks, alone on the GPU, the three builds in turn (bench19.sh);
#  2. together: new's test_cuda and test_cuda_backend, racecheck and memcheck
#     of new's batch kernel, and probes of run 18's racecheck failure on the
#     cluster path (the shipped test_cuda): clusters of 1 and 2 blocks,
#     racecheck with no kernel instrumented, synccheck; and cluster_probe
#     (cluster_probe.cu, carried as .prebuilt/cluster_probe), the same
#     launch without the library, plainly and under racecheck;
#  3. the benchmarks again, if started before ROUND2_BY s (default 360).
# BUILDS, BENCH_FILTER and BENCH_TIMEOUT choose the benchmarks; LIMIT (s a
# process) leaves out the sanitizer jobs that need more (the plain test_cuda
# has PLAIN_LIMIT, default 170 s). Short form (about 280 s): LIMIT=85
# BUILDS="new head" BENCH_TIMEOUT=55 ROUND2_BY=0 and a shorter BENCH_FILTER.
# Run from the repository root with .prebuilt and
# .deps carried.
set -u
L=$PWD/.prebuilt
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
compute-sanitizer --version | tail -1
BENCH_FILTER=${BENCH_FILTER:-BM_RumbaFrame/garment:[012]/fused:0/jacobi:1/threads:0/|BM_RumbaFrame/garment:[01]/fused:0/jacobi:0/threads:0/|BM_RumbaBatch/pairs:132/jacobi:0|BM_CesiumBatch/pairs:528/}
bench() {
  ROUNDS=1 VARIANTS="$1" FILTER="$BENCH_FILTER" BENCH_TIMEOUT=${BENCH_TIMEOUT:-80} bash $L/bench19.sh |
    grep -E 'exit|median|device:|rror' | sed -E 's/min_time:0.300.manual_time_//; s/ +/ /g'
  mkdir -p $OUT/bench-$2 && mv $OUT/bench19/* $OUT/bench-$2/
  echo "(benchmarks $2 done at $(( $(date +%s) - start )) s)"
}
BUILDS=${BUILDS:-new head base}
bench "$BUILDS" 1

mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
LOGS=$OUT/logs; mkdir -p $LOGS
# LIMIT (default 200): seconds a process; a job that needs more is left out.
LIMIT=${LIMIT:-200}
# The plain test_cuda took 122 s on an H200 in run 18, alone: it keeps its
# own limit, so that a short LIMIT does not cut it.
PLAIN_LIMIT=${PLAIN_LIMIT:-$(( LIMIT > 170 ? LIMIT : 170 ))}
fits() { [ "$LIMIT" -ge "$1" ] || { echo "left out (needs about $1 s): $2"; return 1; }; }
# job LOG BUILD(new|head) ENV TOOL-ARGS... -- CASE: one process, its verdict.
job() {
  local log=$1 build=$2 env=$3; shift 3
  local tool=() lib=$L/$build; [ $build = head ] && lib=$L
  while [ "$1" != -- ]; do tool+=("$1"); shift; done; shift
  local s=$(date +%s)
  env LD_LIBRARY_PATH=$lib:$D TRYON_CUDA_GRAPHS=0 $env timeout $LIMIT "${tool[@]}" "$lib/test_cuda" "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|$build|$env|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|Internal Sanitizer|^All tests passed|^test cases:' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
RC=(compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel --kernel-name kns=cub)
SMALL='cuda: a small fused single garment for racecheck'
(
  LD_LIBRARY_PATH=$L/new:$D timeout $PLAIN_LIMIT $L/new/test_cuda --durations yes > $LOGS/plain-new.log 2>&1
  echo "plain-new|new||exit $?|$(grep -E '^All tests passed|^test cases:' $LOGS/plain-new.log)"
  LD_LIBRARY_PATH=$L/new:$D timeout 60 $L/new/test_cuda_backend > $LOGS/backend-new.log 2>&1
  echo "backend-new|new||exit $?|$(tail -2 $LOGS/backend-new.log | tr '\n' ' ')"
) &
# Each with about the seconds it took under racecheck or memcheck in run 18.
fits 190 race-jacobi2 && job race-jacobi2 new "" "${RC[@]}" -- 'cuda: a batch equals single runs\, Jacobi\, 2 blocks a multiprocessor' &
fits 120 race-skinned && job race-skinned new "" "${RC[@]}" -- 'cuda: a batch of skinned bodies equals single runs' &
fits 80 race-small-skinned && job race-small-skinned new "" "${RC[@]}" -- 'cuda: a small skinned batch for racecheck' &
fits 120 mem-gs2 && job mem-gs2 new "" compute-sanitizer --tool memcheck --error-exitcode 9 -- 'cuda: a batch equals single runs\, Gauss-Seidel\, 2 blocks a multiprocessor' &
job race-cap1 head TRYON_CUDA_CLUSTER_BLOCKS=1 "${RC[@]}" -- "$SMALL" &
job race-cap2 head TRYON_CUDA_CLUSTER_BLOCKS=2 "${RC[@]}" -- "$SMALL" &
job race-none head "" compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=no_kernel_is_named_this -- "$SMALL" &
job sync-small head "" compute-sanitizer --tool synccheck --error-exitcode 9 -- "$SMALL" &
# cluster_probe.cu (built here: nvcc -O2 -arch=sm_90): the same launch
# without the library, plainly and under racecheck.
probe() {
  local log=$1; shift
  timeout 60 "$@" > $LOGS/$log.log 2>&1
  echo "$log|exit $?|$(grep -E 'SUMMARY|Internal Sanitizer|values wrong|Error' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
probe probe-16 $L/cluster_probe 16 &
probe probe-race-16 compute-sanitizer --tool racecheck --error-exitcode 9 $L/cluster_probe 16 &
probe probe-race-8 compute-sanitizer --tool racecheck --error-exitcode 9 $L/cluster_probe 8 &
probe probe-race-1 compute-sanitizer --tool racecheck --error-exitcode 9 $L/cluster_probe 1 &
wait
echo "(tests and sanitizers done at $(( $(date +%s) - start )) s)"
grep -E "^[0-9.]+ s:" $LOGS/plain-new.log | sort -rn | head -5
# The second round only where the call's limit leaves time for it.
if [ $(( $(date +%s) - start )) -lt ${ROUND2_BY:-360} ]; then bench "$BUILDS" 2; else echo "(no second round)"; fi
tar -czf $OUT/logs.tgz -C $LOGS . && rm -rf $LOGS
echo "(all done at $(( $(date +%s) - start )) s)"
