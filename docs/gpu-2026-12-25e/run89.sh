#!/usr/bin/env bash
# Run 89, one short call (about 150 s): the final library ("final": counts()
# made at every call, no cache), its whole test_cuda (the batch cases
# check counts() every frame, fused and pair by pair).
# Carry .prebuilt/pack (final.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
new=$R/.prebuilt/final
export LD_LIBRARY_PATH=$new:$D
job test_cuda 240 $new/test_cuda
tar czf $OUT/logs.tgz -C $LOGS .
echo "(all done at $(( $(date +%s) - start )) s)"
