#!/usr/bin/env bash
# Run 90, one call (about 500 s). Three builds (docs/gpu-2026-12-25f/README.md):
#   base  - HEAD's library, its test_cuda (the tie checks in one helper) and bench_cuda;
#   g16   - base with sixteen gather entries in the fused kernels' Jacobi
#           substep (WalkReloadsCorners::gpu_gather_batch 16, was 8);
#   alloc - base with the counts' buffers allocated last in the constructor.
#  1. checks, at once: base's whole test_cuda and test_cuda_backend (the
#     GPU run that 1b1e731 and 31d5fd9 did not get); g16's batch cases, its
#     fused-path agreement (the cluster kernel) and memcheck on its
#     one-block Jacobi batch.
#  2. benchmarks, one process at a time: the Jacobi batch, base g16 g16
#     base; the 7K skirt's Jacobi frame, base alloc alloc base.
# Carry .prebuilt/pack (base.tgz, g16.tgz, alloc.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
P=$R/.prebuilt
elapsed() { echo $(( $(date +%s) - start )); }
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
LD_LIBRARY_PATH=$P/base:$D job test_cuda-base 240 $P/base/test_cuda &
LD_LIBRARY_PATH=$P/base:$D job test_cuda_backend-base 120 $P/base/test_cuda_backend &
LD_LIBRARY_PATH=$P/g16:$D job batch-g16 240 $P/g16/test_cuda '[batch]' &
LD_LIBRARY_PATH=$P/g16:$D job fused-g16 240 $P/g16/test_cuda 'cuda: the fused and multi-kernel paths agree' &
LD_LIBRARY_PATH=$P/g16:$D job mc-batch-jacobi-g16 240 "${MC[@]}" $P/g16/test_cuda \
  "cuda: a batch equals single runs\, Jacobi\, 1 block*" &
wait
save
echo "(checks done at $(elapsed) s)"
# The fused kernels' registers, stack and local memory, base and g16.
command -v cuobjdump > /dev/null || export PATH=/usr/local/cuda/bin:$PATH
for v in base g16; do
  cuobjdump -res-usage $P/$v/libtryon_cuda.so > $LOGS/res-$v.txt 2>&1
  awk '/Function/ {name=$2} /REG:/ {r = s = l = ""; for (i = 1; i <= NF; i++) { if ($i ~ /^REG:/) r = $i; if ($i ~ /^STACK:/) s = $i; if ($i ~ /^LOCAL:/) l = $i }
       k = name ~ /fused_kernel/ ? "fused" : name ~ /cluster_kernel/ ? "cluster" : "";
       if (k != "") print k, r, s, l}' $LOGS/res-$v.txt | sort | uniq -c | sed "s/^/$v: /"
done
save
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/jacobi:1/'
FRAME='BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
[ $(elapsed) -lt 300 ] && bench batch-base-1 $P/base "$BATCH" 50
[ $(elapsed) -lt 350 ] && bench batch-g16-1 $P/g16 "$BATCH" 50
[ $(elapsed) -lt 400 ] && bench frame-base-1 $P/base "$FRAME" 25
[ $(elapsed) -lt 425 ] && bench frame-alloc-1 $P/alloc "$FRAME" 25
[ $(elapsed) -lt 450 ] && bench frame-alloc-2 $P/alloc "$FRAME" 25
[ $(elapsed) -lt 475 ] && bench frame-base-2 $P/base "$FRAME" 25
[ $(elapsed) -lt 500 ] && bench batch-g16-2 $P/g16 "$BATCH" 50
[ $(elapsed) -lt 550 ] && bench batch-base-2 $P/base "$BATCH" 50
echo "(all done at $(elapsed) s)"
