#!/usr/bin/env bash
# Run 86, one short call (about 120 s): the CPU-agreement case with the
# lags of 8 and the solvers' own schedules added (test_cuda rebuilt; the
# library is run 85's "counts"), its printed differences, memcheck on it;
# then the second round of run 85's benchmarks in the other order
# (counts, then comb).
# Carry .prebuilt/pack (comb.tgz, counts.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
new=$R/.prebuilt/counts base=$R/.prebuilt/comb
elapsed() { echo $(( $(date +%s) - start )); }
AGREE='cuda: the GPU agrees with the CPU backend'
export LD_LIBRARY_PATH=$new:$D
job agree 120 $new/test_cuda "$AGREE" &
job mc-agree 200 compute-sanitizer --tool memcheck --error-exitcode 9 $new/test_cuda "$AGREE" &
wait
unset LD_LIBRARY_PATH
grep -A1 "largest CPU-GPU" $LOGS/agree.log | grep -v "^--" | sed -E "s/^ +//" | paste -d" " - -
save
FRAMES='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/'
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/jacobi:0/'
bench frames-counts-2 $new "$FRAMES" 45
bench frames-comb-2 $base "$FRAMES" 45
bench batch-comb-2 $base "$BATCH" 50
bench batch-counts-2 $new "$BATCH" 50
echo "(all done at $(elapsed) s)"
