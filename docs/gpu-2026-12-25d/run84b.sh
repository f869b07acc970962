#!/usr/bin/env bash
# Run 84's second command, on the same warm H100 (about 55 s): base's and
# comb's rows, base first. Carry .prebuilt/pack (base.tgz, comb.tgz) and .deps.
source docs/gpu-2026-12-22/device_setup.sh > /dev/null
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run84b; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh
ROWS='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/|BM_RumbaFrame/garment:0/fused:0/jacobi:0/threads:0/|BM_CesiumBatch/pairs:1056/blocks_per_sm:1/'
bench base-2 $R/.prebuilt/base "$ROWS" 60
bench comb-2 $R/.prebuilt/comb "$ROWS" 60
echo "(done at $(( $(date +%s) - start )) s)"
