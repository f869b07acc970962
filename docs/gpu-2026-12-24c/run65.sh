#!/usr/bin/env bash
# Run 65, one call (about 150 s): main's single-garment target rows (the
# 7K skirt, the dress, the 100K and 1M skirts on the Rumba, both solvers,
# multi-kernel and fused paths where they run) and the LBVH build of 1M
# triangles, the rows of run 60's last step, on whichever card comes.
# BUILD=NAME: .prebuilt/NAME in place of .prebuilt/main. Carry it and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
B=${BUILD:-main}; MAIN=$R/.prebuilt/$B; [ -e /tmp/$B ] || ln -s $M /tmp/$B
LOGS=/tmp/run65-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
bench targets-$B $MAIN 'BM_RumbaFrame/garment:[0-3]/fused:[01]/jacobi:[01]/threads:0/|BM_CudaLbvhBuild/1000000' 240
echo "(all done at $(( $(date +%s) - start )) s)"
