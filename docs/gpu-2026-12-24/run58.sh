#!/usr/bin/env bash
# Run 58, one call (about 450 s): run57.sh on .prebuilt/shared (main's whole
# test_cuda, since the batch construction change), then run56.sh
# (colour-weights.patch against main with ROUNDS=1, then the stage clocks).
# Carry .prebuilt/shared, .prebuilt/weights, .prebuilt/clocks and .deps
# (about 62 MiB with the tree). Logs in $OUT.
set -u
start=$(date +%s)
DIR=.prebuilt/shared bash docs/gpu-2026-12-24/run57.sh
mkdir -p $OUT/run57 && mv $OUT/test_cuda.log $OUT/run57/
echo "(run57 done at $(( $(date +%s) - start )) s)"
bash docs/gpu-2026-12-24/run56.sh
echo "(run58 done at $(( $(date +%s) - start )) s)"
