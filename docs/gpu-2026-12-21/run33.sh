#!/usr/bin/env bash
# Run 33, one call (about 250 s), this tree's build (.prebuilt/lanes): every
# `cuda` test case under memcheck, one process each, test_cuda_backend under
# memcheck, and the whole test_cuda plainly (scripts/gpu_sanitize_all.sh with
# racecheck left out: the lanes' kernel has no shared memory, the one kind
# racecheck checks, and run 29 found 0 hazards on the lanes' case with every
# kernel instrumented). Run from the repository root with .prebuilt/lanes and
# .deps carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lanes M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run33: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend RACECHECK_MATCH='^$'
export JOBS=${JOBS:-15} LIMIT=${LIMIT:-220} TOTAL=${TOTAL:-240}
bash scripts/gpu_sanitize_all.sh
