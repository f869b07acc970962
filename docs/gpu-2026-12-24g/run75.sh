#!/usr/bin/env bash
# Run 75, one call (about 250 s on a warm card): the feature points' wider
# candidate search ("reach": the search reaches as far as a feature point's
# previous candidate) against the commit before it ("confirm", 0fa67fb).
# Both are built by make_prebuilt_patch.sh NAME none and packed by
# pack74.sh; carry .prebuilt/pack and .deps.
#  1. bench rows: confirm, reach;
#  2. reach's whole test_cuda and memcheck of its one-block batch cases;
#  3. bench rows again: reach, confirm.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
for b in confirm reach; do [ -e /tmp/$b ] || ln -s $M /tmp/$b; done
LOGS=/tmp/run75-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-3]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/'
for b in confirm reach; do bench rows-${b}1 $R/.prebuilt/$b "$ROWS" 120; done
batch_checks $R/.prebuilt/reach reach 'Gauss-Seidel\, 1' 'Jacobi\, 1'
wait
save
for b in reach confirm; do bench rows-${b}2 $R/.prebuilt/$b "$ROWS" 120; done
echo "(all done at $(( $(date +%s) - start )) s)"
