#!/usr/bin/env bash
# Run 93, one call (about 430 s): the sanitizer sweep of the final library
# ("final": base with sixteen gather entries in every kernel, as merged),
# scripts/gpu_sanitize_all.sh: memcheck (graphs on) of every `cuda` case
# and test_cuda_backend, racecheck (graphs off; the kernels with shared
# memory instrumented) of every case but the two cluster-path cases that
# stop the sanitizer with its internal error (runs 17 to 52), and the
# whole test_cuda once plainly.
# `SHORT=1 bash run93.sh`: the memcheck part alone (about 250 s).
# Carry .prebuilt/pack (final.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
F=$R/.prebuilt/final
export LD_LIBRARY_PATH=$F:$D TEST_CUDA=$F/test_cuda TEST_CUDA_BACKEND=$F/test_cuda_backend
export JOBS=12 LIMIT=280 LONG_LIMIT=380 TOTAL=400
export SKIP='fused and multi-kernel paths agree|too large for a block'
# SHORT=1: memcheck alone (no racecheck), within about 230 s.
[ "${SHORT:-0}" = 1 ] && export RACECHECK_MATCH='^$' LIMIT=200 TOTAL=220
bash scripts/gpu_sanitize_all.sh 2>&1 | grep -vE '^(memcheck|racecheck)-[0-9]+[|].*SUMMARY: 0 (errors|hazards).*All tests passed'
cp /tmp/tryon-sanitize-logs/summary.txt $LOGS/sanitize-summary.txt 2>/dev/null
tar czf $OUT/logs.tgz -C $LOGS .
echo "(all done at $(( $(date +%s) - start )) s)"
