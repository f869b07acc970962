#!/usr/bin/env bash
# Run 91, one call (about 330 s): every target row of issue 5 on the shipped
# library ("base" of run 90), in one process a group, medians of 3:
#  - the 7K skirt, the dress and the 100K skirt: both solvers, the
#    multi-kernel path (what `automatic` runs) beside the cluster path;
#  - the 1M skirt, both solvers, the multi-kernel path;
#  - the CesiumMan batch of 1,056 pairs, both solvers;
#  - the LBVH build and refit of 1M triangles;
#  - then g16 and base on the cluster path's Jacobi frames.
# Carry .prebuilt/pack (base.tgz) and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench
B=$R/.prebuilt/base
elapsed() { echo $(( $(date +%s) - start )); }
bench lbvh $B 'BM_CudaLbvh(Build|Refit)/1000000' 40
grep -E '_median' $LOGS/lbvh.txt | sed -E 's/ +/ /g' | cut -d' ' -f1-4
[ $(elapsed) -lt 200 ] && bench frames $B 'BM_RumbaFrame/garment:[0-2]/fused:[01]/jacobi:[01]/threads:0/' 110
[ $(elapsed) -lt 330 ] && bench frames-1m $B 'BM_RumbaFrame/garment:3/fused:0/jacobi:[01]/threads:0/' 90
[ $(elapsed) -lt 440 ] && bench batch $B 'BM_CesiumBatch/pairs:1056/blocks_per_sm:1/jacobi:[01]/' 100
# g16 against base on the cluster path's Jacobi frames (its other kernels are base's).
[ $(elapsed) -lt 480 ] && bench cluster-g16 $R/.prebuilt/g16 'BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/' 60
[ $(elapsed) -lt 540 ] && bench cluster-base $B 'BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/' 60
echo "(all done at $(elapsed) s)"
