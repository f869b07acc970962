#!/usr/bin/env bash
# Run 74, one call (about 330 s on a warm card): why the confirmed contact
# (779ed2b, 0fa67fb) slowed the CesiumMan batch by 14 % on an H100 (run 73),
# and whether keeping its query out of line (TRYON_COLD) helps. Builds, each
# HEAD (0fa67fb) with a patch, by make_prebuilt_patch.sh:
#   confirm  HEAD: the query inlined;
#   cold     the query out of line (nearest_contact_within, TRYON_COLD);
#   off      the query's code in place but never run (its condition is
#            c.distance < -1e30): the codegen's cost without the queries';
#   restrict 17cf566, before the confirmed contact.
# The four travel packed (.prebuilt/pack/NAME.tgz: pack74.sh), to stay under
# the 64 MiB a call carries. Carry .prebuilt/pack and .deps.
#  1. bench rows: confirm, cold, off, restrict;
#  2. cold's whole test_cuda and memcheck of its one-block batch cases;
#  3. bench rows again: cold, confirm.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
for f in .prebuilt/pack/*.tgz; do tar xzf $f -C .prebuilt; done
for b in restrict confirm cold off; do [ -e /tmp/$b ] || ln -s $M /tmp/$b; done
LOGS=/tmp/run74-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[0-3]/fused:0/jacobi:[01]/threads:0/|BM_RumbaFrame/garment:[01]/fused:1/jacobi:1/threads:0/'
for b in confirm cold off restrict; do bench rows-${b}1 $R/.prebuilt/$b "$ROWS" 120; done
batch_checks $R/.prebuilt/cold cold 'Gauss-Seidel\, 1' 'Jacobi\, 1'
wait
save
for b in cold confirm; do bench rows-${b}2 $R/.prebuilt/$b "$ROWS" 120; done
echo "(all done at $(( $(date +%s) - start )) s)"
