#!/usr/bin/env bash
# Run 48, one call (about 540 s): step 2 of run47.sh, which run 47 ran out
# of time for, with the device's compute-sanitizer (2025.3.1; in run 47 it
# and the wheel's 2026.4.0 both passed the small cluster-path case under
# racecheck, which this tool failed with an internal error in runs 17 to
# 26). memcheck over every `cuda` case and test_cuda_backend (graphs on),
# racecheck over every case and test_cuda_backend (graphs off; the kernels
# with shared memory and the cluster kernel instrumented), the long ones and
# the cluster-path cases first, and the whole test_cuda plainly. The lines
# go straight to $OUT/sweep.log. Run from the repository root with
# .prebuilt/batch and .deps carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/batch M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run48: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend
export RACECHECK_KERNELS=${RACECHECK_KERNELS:-fused_kernel cub for_each_chunks cluster}
export FIRST='fused and multi-kernel paths agree|too large for a block|small fused single garment|cluster.s size'
export JOBS=${JOBS:-15} LIMIT=${LIMIT:-480} LONG_LIMIT=${LONG_LIMIT:-480} TOTAL=${TOTAL:-500}
bash scripts/gpu_sanitize_all.sh > $OUT/sweep.log 2>&1
cp /tmp/tryon-sanitize-logs/jobs.txt $OUT/sanitize-jobs.txt 2>/dev/null
grep -E 'SUMMARY: [1-9]|Internal|LIMIT|exit [1-9]' $OUT/sweep.log | cut -c1-300
tail -3 $OUT/sweep.log
