#!/usr/bin/env bash
# Run 56, one call (about 420 s): run53.sh with ROUNDS=1 (colour-weights.patch
# against main, one process a build, with the patch's test_cuda and
# memcheck) and then run54.sh (the batch's stage clocks). For a session whose
# device time is short. Carry .prebuilt/shared, .prebuilt/weights,
# .prebuilt/clocks and .deps (about 62 MiB with the tree). Logs in $OUT.
set -u
start=$(date +%s)
ROUNDS=1 bash docs/gpu-2026-12-24/run53.sh
echo "(run53 done at $(( $(date +%s) - start )) s)"
bash docs/gpu-2026-12-24/run54.sh
echo "(all done at $(( $(date +%s) - start )) s)"
