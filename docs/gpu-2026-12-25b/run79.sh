#!/usr/bin/env bash
# Run 79, one call (about 250 s on a warm card): longer first-query lags
# (SimParams::first_query_lag 4 to 8, alone and with refresh_lead 1 and 4),
# two rounds of BM_RumbaFrameFirstQueryLag in one process each ("lag79":
# 4826140's library, the bench with the longer lags). Each row against
# lead 0, lag 0 of the same round.
# Carry .prebuilt/pack (lag79.tgz: docs/gpu-2026-12-24g/pack74.sh) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run79-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
LAG='BM_RumbaFrameFirstQueryLag/garment:[01]/jacobi:[01]/(lead:0/lag:[0468]|lead:[14]/lag:[0357])/'
bench rows-lag1 $R/.prebuilt/lag79 "$LAG" 200
bench rows-lag2 $R/.prebuilt/lag79 "$LAG" 200
echo "(all done at $(( $(date +%s) - start )) s)"
