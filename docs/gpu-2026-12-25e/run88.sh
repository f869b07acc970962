#!/usr/bin/env bash
# Run 88, on run 87's warm machine (about 145 s): the whole test_cuda of
# counts with the agreement case that allows the feature points' ties, and
# memcheck on that case.
# Carry .prebuilt/pack (comb.tgz, counts.tgz) and .deps.
source docs/gpu-2026-12-22/device_setup.sh > /dev/null
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
new=$R/.prebuilt/counts
export LD_LIBRARY_PATH=$new:$D
job test_cuda 240 $new/test_cuda &
job mc-agree 240 compute-sanitizer --tool memcheck --error-exitcode 9 $new/test_cuda 'cuda: the GPU agrees with the CPU backend' &
wait
tar czf $OUT/logs.tgz -C $LOGS .
