#!/usr/bin/env bash
# Run 24, one call (about 420 s), the shipped code (.prebuilt/faces):
#  1. cluster_probe_local "count" (a warp shuffle and an atomic a warp
#     inside the cluster kernel, as ClusterExec::count) plainly and under
#     racecheck at 16 and 1 blocks;
#  2. every cuda test case under memcheck and under racecheck, one process
#     each, and the whole test_cuda plainly (scripts/gpu_sanitize_all.sh).
# Run from the repository root with .prebuilt and .deps carried.
set -u
R=$(pwd -P) P=$(pwd -P)/.prebuilt F=$(pwd -P)/.prebuilt/faces M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run24: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$F:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
mkdir -p $OUT/probes
probe() {  # probe LOG COMMAND...
  local log=$1; shift
  timeout 60 "$@" > $OUT/probes/$log.log 2>&1
  echo "$log|exit $?|$(grep -E 'SUMMARY|Internal Sanitizer|values wrong|rror' $OUT/probes/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
probe count-16 $P/cluster_probe_local 16 count &
probe count-race-16 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_local 16 count &
probe count-race-1 compute-sanitizer --tool racecheck --error-exitcode 9 $P/cluster_probe_local 1 count &
wait
export TEST_CUDA=$F/test_cuda TEST_CUDA_BACKEND=$F/test_cuda_backend JOBS=${JOBS:-15} TOTAL=${TOTAL:-400} LONG_LIMIT=${LONG_LIMIT:-390} LIMIT=${LIMIT:-300}
bash scripts/gpu_sanitize_all.sh
