#!/usr/bin/env bash
# Run 54, one call (about 120 s; not run yet): the CesiumMan batch's frame
# split by stage, with stage-clocks.patch's diagnostic library
# (.prebuilt/clocks: stage_clocks and its libtryon_cuda.so, made by
# CLOCKS=1 make_prebuilt53.sh). 264 walks (one wave at 2 blocks a
# multiprocessor on 132 multiprocessors) and 1,056 (four), Gauss-Seidel and
# Jacobi, 4 frames each past the warm-up; each frame launched as one kernel
# gives the mean cycles a block of each of its barriers' stages, in
# frame.hpp's order. Carry .prebuilt/clocks and .deps. Logs in $OUT.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start; /work/main, .deps, the scene
C=$R/.prebuilt/clocks
export LD_LIBRARY_PATH=$C:$D
nvidia-smi --query-gpu=clocks.max.sm --format=csv,noheader
for run in "264 0" "264 1" "1056 0" "1056 1"; do
  set -- $run
  log=$OUT/clocks-$1-$2.txt
  start=$(date +%s)
  timeout 100 $C/stage_clocks $1 $2 4 > $log 2>&1
  echo "stage_clocks $1 pairs, jacobi $2: exit $?, $(( $(date +%s) - start )) s; $(grep -cE '^frame .* barriers' $log) frames; $(grep 'all stages' $log | tr '\n' ' ')"
done
