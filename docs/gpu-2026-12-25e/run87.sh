#!/usr/bin/env bash
# Run 87, one short call (about 250 s): the CPU-agreement case with the
# feature points' ties allowed (as the contacts' are), over the lags of 8
# and the solvers' own schedules, and its printed differences (the library
# is run 85's "counts"); the registers of the kernels that hold the
# Jacobi end of a substep or the refresh's take, in comb and counts
# (cuobjdump); the Jacobi frames once more, comb, counts, counts, comb.
# Carry .prebuilt/pack (comb.tgz, counts.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
new=$R/.prebuilt/counts base=$R/.prebuilt/comb
LD_LIBRARY_PATH=$new:$D job agree 300 $new/test_cuda 'cuda: the GPU agrees with the CPU backend'
grep -A2 "largest CPU-GPU" $LOGS/agree.log | grep -v "^--" | sed -E "s/^ +//" | paste -d" " - - -
grep -B3 -A12 'FAILED' $LOGS/agree.log | grep -vE '^ *-?1,|^ *\(0x' | head -60
save
command -v cuobjdump > /dev/null || export PATH=/usr/local/cuda/bin:$PATH
for v in comb counts; do
  cuobjdump -res-usage .prebuilt/$v/libtryon_cuda.so > $LOGS/res-$v.txt 2>&1
  awk '/Function/ {name=$2} /REG:/ {r = l = ""; for (i = 1; i <= NF; i++) { if ($i ~ /^REG:/) r = $i; if ($i ~ /^LOCAL:/) l = $i }
       k = name ~ /fused_kernel/ ? "fused" : name ~ /TakeRefreshed/ ? "take" : name ~ /JacobiSubstep/ ? "jacobi-stage" : "";
       if (k != "") print k, r, l}' $LOGS/res-$v.txt | sort | uniq -c | sed "s/^/$v: /"
done
save
FRAMES='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/'
bench frames-comb-3 $base "$FRAMES" 45
bench frames-counts-3 $new "$FRAMES" 45
bench frames-counts-4 $new "$FRAMES" 45
bench frames-comb-4 $base "$FRAMES" 45
echo "(all done at $(( $(date +%s) - start )) s)"
