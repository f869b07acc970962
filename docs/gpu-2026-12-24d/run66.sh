#!/usr/bin/env bash
# Run 66: walk-distances.patch ("walk": the collision's walk keeps only
# the neighbours' distances through its loop and takes the winner's
# contact after it, so the losers' normals are not loaded; ptxas, at HEAD
# e286d5c: TetherCollide 80 -> 58 registers, JacobiSubstep 88 -> 66, the
# batch kernel's spills at 64 registers 540 / 744 -> 252 / 356 bytes with
# Gauss-Seidel and 308 / 456 -> 152 / 204 with Jacobi) against main.
# walk-closest-points.patch ("walkc") keeps the neighbours' closest points
# and corners through the loop and loads only the winner's normal after
# it, at the same depth of dependent loads as main.
# STEPS (default "bench checks bench2"):
#  bench:  BM_CesiumBatch at 1,056 pairs (1 and 2 blocks, both solvers) and
#          the 7K skirt's and the dress's multi-kernel frames (both solvers),
#          for each build of BUILDS (default "main walk walkc") in turn;
#  checks: the whole test_cuda of each build of CHECKED (default "walk
#          walkc"), and memcheck on its 1-block batch cases;
#  bench2: bench again in the reverse order.
# The session of 2026-12-24 from 13:23 UTC ran STEPS=bench with BUILDS="main
# walk walk2x768" (walk2x768: walk-2x768.patch, two blocks of 768 threads
# at 40 registers), the first call of run 66.
# ROWS: another benchmark filter.
# Run 69, prepared and not run (about 150 s; the fused:1 rows are the
# cluster path, which takes the fused walk too): walk-policy.patch ("hybrid":
# the fused paths with walk's form of the walk, the per-element kernels
# with walkc's, which main now has) against main:
#   STEPS="bench checks bench2" BUILDS="main hybrid" CHECKED=hybrid \
#   ROWS='BM_CesiumBatch/pairs:1056/blocks_per_sm:1/|BM_RumbaFrame/garment:[01]/fused:[01]/jacobi:1/threads:0/' \
#   bash docs/gpu-2026-12-24d/run66.sh
# with .prebuilt/main built from HEAD, 8f10fcc or later
# (docs/gpu-2026-12-24c/make_prebuilt_main.sh), and .prebuilt/hybrid from
# make_prebuilt_patch.sh hybrid docs/gpu-2026-12-24d/walk-policy.patch.
# Carry .prebuilt/NAME for each build and .deps (make_prebuilt_patch.sh
# NAME PATCH builds each from HEAD).
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start, job; /work/main, .deps, the scene
BUILDS=${BUILDS:-main walk walkc} CHECKED=${CHECKED:-walk walkc}
for n in $BUILDS; do [ -e /tmp/$n ] || ln -s $M /tmp/$n; done
LOGS=/tmp/run66-logs; mkdir -p $LOGS
source docs/gpu-2026-12-24c/bench_rows.sh  # save, bench, batch_checks
ROWS=${ROWS:-'BM_CesiumBatch/pairs:1056/|BM_RumbaFrame/garment:[01]/fused:0/jacobi:[01]/threads:0/'}
reversed() { local out=; for b in "$@"; do out="$b $out"; done; echo $out; }
for step in ${STEPS:-bench checks bench2}; do
  case $step in
    bench) for b in $BUILDS; do bench rows-${b}1 $R/.prebuilt/$b "$ROWS" 100; done ;;
    bench2) for b in $(reversed $BUILDS); do bench rows-${b}2 $R/.prebuilt/$b "$ROWS" 100; done ;;
    checks)
      for b in $CHECKED; do
        batch_checks $R/.prebuilt/$b $b 'Gauss-Seidel\, 1' 'Jacobi\, 1'
        wait
        for f in $LOGS/memcheck-Gauss-Seidel.log $LOGS/memcheck-Jacobi.log; do mv "$f" "${f%.log}-$b.log"; done
      done
      save ;;
  esac
done
echo "(all done at $(( $(date +%s) - start )) s)"
