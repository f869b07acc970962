#!/usr/bin/env bash
# Run 47, one call (about 500 s): main (57d6fa5; its library is fe201df's,
# the build in .prebuilt/batch: the two differ in comments only).
#  1. compute-sanitizer 13.5.76 (the pip wheel nvidia-cuda-sanitizer-api,
#     carried in .prebuilt/sanitizer) beside the device's own: versions, and
#     racecheck with each on a batch case (known clean) and on the small
#     cluster-path case, which the device's failed with an internal error in
#     runs 17 to 26.
#  2. scripts/gpu_sanitize_all.sh with the newer tool if it ran both cases
#     of step 1, else the device's: memcheck over every `cuda` case and
#     test_cuda_backend (graphs on), racecheck over every case (graphs off;
#     the kernels with shared memory and the cluster kernel instrumented),
#     the cluster-path cases first, and the whole test_cuda plainly.
# Run from the repository root with .prebuilt/batch, .prebuilt/sanitizer and
# .deps carried. Logs in $OUT.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/batch M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run47: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
mkdir -p /tmp/san && (cd /tmp/san && python3 -m zipfile -e $R/.prebuilt/sanitizer/*.whl . ) || exit 1
NEWDIR=/tmp/san/nvidia/cu13/compute-sanitizer
chmod +x $NEWDIR/compute-sanitizer $NEWDIR/TreeLauncher* 2>/dev/null
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
echo "device's: $(command -v compute-sanitizer) $(compute-sanitizer --version | tail -1)"
echo "wheel's:  $($NEWDIR/compute-sanitizer --version 2>&1 | tail -1)"
mkdir -p $OUT/step1
step1() {  # SANITIZER LABEL CASE
  local start=$(date +%s)
  TRYON_CUDA_GRAPHS=0 timeout 200 "$1" --tool racecheck --error-exitcode 9 $N/test_cuda "$3" > $OUT/step1/$2.log 2>&1
  local rc=$?
  echo "$2: exit $rc, $(( $(date +%s) - start )) s: $(grep -E 'RACECHECK SUMMARY|Internal Sanitizer|^All tests passed|^test cases:' $OUT/step1/$2.log | tr '\n' ' ')"
  return $rc
}
step1 $NEWDIR/compute-sanitizer new-batch "cuda: a small skinned batch for racecheck" & p1=$!
step1 $NEWDIR/compute-sanitizer new-cluster "cuda: a small fused single garment for racecheck" & p2=$!
step1 compute-sanitizer old-cluster "cuda: a small fused single garment for racecheck" & p3=$!
wait $p1; r1=$?; wait $p2; r2=$?; wait $p3
if [ $r1 = 0 ] && [ $r2 = 0 ]; then
  echo "step 2 with the wheel's compute-sanitizer"; export PATH=$NEWDIR:$PATH
else
  echo "step 2 with the device's compute-sanitizer"
fi
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend
export RACECHECK_KERNELS=${RACECHECK_KERNELS:-fused_kernel cub for_each_chunks cluster}
export FIRST='fused and multi-kernel paths agree|too large for a block|small fused single garment|cluster.s size'
export JOBS=${JOBS:-15} LIMIT=${LIMIT:-280} LONG_LIMIT=${LONG_LIMIT:-280} TOTAL=${TOTAL:-400}
bash scripts/gpu_sanitize_all.sh 2>&1 | grep -vE '^(memcheck|racecheck)-[0-9]+[|].*SUMMARY: 0 (errors|hazards).*All tests passed'
cp /tmp/tryon-sanitize-logs/summary.txt $OUT/sanitize-summary.txt 2>/dev/null
cp /tmp/tryon-sanitize-logs/jobs.txt $OUT/sanitize-jobs.txt 2>/dev/null
