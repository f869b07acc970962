#!/usr/bin/env bash
# Run 55, one call: run54.sh (the batch's stage clocks, about 120 s) and then
# run52.sh (racecheck of the two cluster-path cases left, with the time the
# call has left, up to 500 s). Carry .prebuilt/clocks, .prebuilt/shared and
# .deps. Logs in $OUT.
set -u
start=$(date +%s)
bash docs/gpu-2026-12-24/run54.sh
left=$(( 570 - ( $(date +%s) - start ) ))
[ $left -gt 500 ] && left=500
echo "(run54 done at $(( $(date +%s) - start )) s; racecheck gets ${left} s)"
LIMIT=$(( left - 10 )) TOTAL=$left bash docs/gpu-2026-12-24/run52.sh
echo "(all done at $(( $(date +%s) - start )) s)"
