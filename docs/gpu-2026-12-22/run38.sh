#!/usr/bin/env bash
# Run 38, one call (about 520 s): main after the merge of refit-chunks
# (32003b6; its library is 357548e's, the build in .prebuilt/new):
#  1. scripts/gpu_sanitize_all.sh: every `cuda` case and test_cuda_backend
#     under memcheck (graphs on), one process each; racecheck with only the
#     refit's chunk kernel instrumented (for_each_chunks, the one kernel of
#     the multi-kernel path with shared memory) over every case but the four
#     cluster-path ones (racecheck fails on the cluster kernel with nothing
#     instrumented, runs 17 to 26) and the Gauss-Seidel batches (they do not
#     launch the chunk kernel, and took over 390 s in run 24); the whole
#     test_cuda plainly. Logs in $OUT/sanitize-logs.tgz.
#  2. run35.sh with what time is left: ncu's stall reasons of the 7K
#     skirt's stages (.prebuilt/lineinfo: the same code with -lineinfo).
# Run from the repository root with .prebuilt/new, .prebuilt/lineinfo and
# .deps carried (make_prebuilt38.sh). STEPS="1" or "2" runs one step.
set -u
STEPS=${STEPS:-1 2}
R=$(pwd -P) N=$(pwd -P)/.prebuilt/new M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run38: $M is not this tree"; exit 1; }
if [[ " $STEPS " == *" 1 "* ]]; then
  mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
  [ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
  ( export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
    export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend RACECHECK_KERNELS=for_each_chunks
    export SKIP='fused and multi-kernel paths agree|too large for a block|small fused single garment|cluster.s size|Gauss-Seidel, [12] block'
    export JOBS=${JOBS:-15} LIMIT=${LIMIT:-300} TOTAL=${TOTAL:-360}
    bash scripts/gpu_sanitize_all.sh 2>&1 | grep -vE '^(memcheck|racecheck)-[0-9]+[|].*SUMMARY: 0 (errors|hazards).*All tests passed' )
fi
[[ " $STEPS " == *" 2 "* ]] && bash docs/gpu-2026-12-22/run35.sh
