#!/usr/bin/env bash
# Run 71, one call (about 180 s on a warm card):
#  1. run70.sh: the batch kernel's spills by source line (.prebuilt/lineinfo);
#  2. the CesiumMan batch at 1,056 pairs, one block a multiprocessor, both
#     solvers, for .prebuilt/hybrid (HEAD's library: e169861 with
#     walk-policy.patch, = 04b1ff8) and .prebuilt/restrict (the same with
#     restrict.patch: the batch kernel's programs pointer __restrict__), in
#     the order hybrid, restrict, restrict, hybrid;
#  3. HEAD's single-garment target rows and the LBVH build (as run65.sh;
#     TARGETS=0 leaves them out);
#  4. restrict's whole test_cuda, and memcheck on its one-block batch cases.
# Both builds come from docs/gpu-2026-12-24c/make_prebuilt_patch.sh. Carry
# .prebuilt/lineinfo, .prebuilt/hybrid, .prebuilt/restrict and .deps.
set -u
bash docs/gpu-2026-12-24e/run70.sh
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for b in hybrid restrict; do [ -e /tmp/$b ] || ln -s $M /tmp/$b; done
LOGS=/tmp/run71-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
BATCH='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/'
bench batch-hybrid1 $R/.prebuilt/hybrid "$BATCH" 100
bench batch-restrict1 $R/.prebuilt/restrict "$BATCH" 100
bench batch-restrict2 $R/.prebuilt/restrict "$BATCH" 100
bench batch-hybrid2 $R/.prebuilt/hybrid "$BATCH" 100
[ "${TARGETS:-1}" = 0 ] || bench targets-hybrid $R/.prebuilt/hybrid 'BM_RumbaFrame/garment:[0-3]/fused:[01]/jacobi:[01]/threads:0/|BM_CudaLbvhBuild/1000000' 240
batch_checks $R/.prebuilt/restrict restrict 'Gauss-Seidel\, 1' 'Jacobi\, 1'
wait
save
echo "(all done at $(( $(date +%s) - start )) s)"
