#!/usr/bin/env bash
# Run 83, one call (about 480 s): the Jacobi gather's batch of entries and
# the frame's counts, measured against the shipped code.
#  - base: 1e600c5's library (eight entries a gather batch);
#  - split16: sixteen entries a batch in the per-element kernels
#    (WalkKeepsCorners::gpu_gather_batch), eight in the fused ones, so that
#    a grid vertex's 12 entries take one round of loads where they took two;
#  - g12: twelve entries a batch in every kernel (JacobiSubstep::kGatherBatch);
#  - lazy: the counts of feature points and contacts made by
#    Simulator::stats when asked, not in every frame (and the tests' rising
#    sphere shared).
# Registers and local memory of each build's JacobiSubstep and fused
# kernels (cuobjdump); the rows in the order base, split16, g12, lazy, then
# back; between the rounds, the whole test_cuda of each build but g12, and
# memcheck of lazy's on a batch case and the fused-path agreement.
# Carry .prebuilt/pack (base, split16, g12, lazy: docs/gpu-2026-12-24g/pack74.sh) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
LOGS=/tmp/run83-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
command -v cuobjdump > /dev/null || export PATH=/usr/local/cuda/bin:$PATH
V="base split16 g12 lazy"
for v in $V; do
  cuobjdump -res-usage .prebuilt/$v/libtryon_cuda.so > $LOGS/res-$v.txt 2>&1
  awk '/Function/ {name=$2} /REG:/ {r = l = ""; for (i = 1; i <= NF; i++) { if ($i ~ /^REG:/) r = $i; if ($i ~ /^LOCAL:/) l = $i }
       k = name ~ /fused_kernel/ ? "fused" : name ~ /JacobiSubstep/ ? "jacobi-stage" : ""; if (k != "") print k, r, l}' \
    $LOGS/res-$v.txt | sort | uniq -c | sed "s/^/$v: /"
done
ROWS='BM_RumbaFrame/garment:[0-2]/fused:0/jacobi:1/threads:0/|BM_RumbaFrame/garment:[01]/fused:0/jacobi:0/threads:0/|BM_CesiumBatch/pairs:1056/blocks_per_sm:1/'
for v in $V; do bench $v-1 $R/.prebuilt/$v "$ROWS" 80; done
for v in base split16 lazy; do
  LD_LIBRARY_PATH=$R/.prebuilt/$v:$D job test_cuda-$v 220 $R/.prebuilt/$v/test_cuda &
done
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
export LD_LIBRARY_PATH=$R/.prebuilt/lazy:$D
job memcheck-lazy-batch 220 "${MC[@]}" .prebuilt/lazy/test_cuda "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
job memcheck-lazy-fused 220 "${MC[@]}" .prebuilt/lazy/test_cuda 'cuda: the fused and multi-kernel paths agree' &
unset LD_LIBRARY_PATH
wait
save
elapsed() { echo $(( $(date +%s) - start )); }
for v in lazy g12 split16 base; do
  [ $(elapsed) -lt 440 ] && bench $v-2 $R/.prebuilt/$v "$ROWS" 60
done
echo "(all done at $(elapsed) s)"
