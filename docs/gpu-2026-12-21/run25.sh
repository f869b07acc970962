#!/usr/bin/env bash
# Run 25, one call (about 150 s): which part of the cluster kernel racecheck
# fails on. .prebuilt/bisect holds test_cuda, bench_cuda and
# libtryon_cuda.so built with cluster-bisect.patch and -DTRYON_PROBE_CLUSTER
# (make_bisect.sh): TRYON_PROBE_CLUSTER_MASK leaves parts of the cluster
# kernel out (1: the feature points, 2: the whole solve, 4: the counts,
# 8: the substeps, keeping the first stage; with 8, 16 leaves the
# candidates out of that stage and 32 keeps them alone). MASKS lists the
# masks (default: run 25's). A mask that leaves parts out
# gives wrong results, so the test's checks fail; what is read here is
# whether the tool reports its internal error. Each mask runs under
# racecheck twice: the small cluster test case, and the 7K skirt's
# fused-path benchmark (no checks, every kind of frame).
set -u
R=$(pwd -P) B=$(pwd -P)/.prebuilt/bisect M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run25: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$B:/tmp/deps/usr/lib/x86_64-linux-gnu TRYON_CUDA_GRAPHS=0
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
# bench_cuda names its data under its build folder and its scenes under its
# source folder (make_bisect.sh: /tmp/bcl and /tmp/bisect-src).
mkdir -p /tmp/bcl && ln -sfn $M/build/data /tmp/bcl/data
[ -e /tmp/bisect-src ] || ln -s $M /tmp/bisect-src
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
LOGS=$OUT/logs; mkdir -p $LOGS
SMALL='cuda: a small fused single garment for racecheck'
RC=(compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=fused_kernel --kernel-name kns=cub)
job() {  # job LOG MASK COMMAND...
  local log=$1 mask=$2; shift 2
  local s=$(date +%s)
  TRYON_PROBE_CLUSTER_MASK=$mask timeout ${LIMIT:-120} "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|mask $mask|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'RACECHECK SUMMARY|Internal Sanitizer|^All tests passed|^test cases:|median' $LOGS/$log.log | sed 's/^=* *//; s/ \+/ /g' | tr '\n' ' ')"
}
for mask in ${MASKS:-0 1 2 3 4 8 13}; do
  job test-$mask $mask "${RC[@]}" $B/test_cuda "$SMALL" &
  job bench-$mask $mask "${RC[@]}" $B/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:0/fused:1/jacobi:1/threads:0/' --benchmark_min_time=0.01 &
done
job plain-test-0 0 $B/test_cuda "$SMALL" &
job plain-bench-0 0 $B/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:0/fused:1/jacobi:1/threads:0/' --benchmark_min_time=0.01 &
wait
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
