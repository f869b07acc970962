#!/bin/bash
# bash docs/gpu-2026-12-25/lead_ensemble.sh SCENE SOLVER [BUILD_DIR], in the
# repository root: SCENE (examples/scenes/*.json) with SOLVER at three
# thicknesses (3.8, 4.0 and 4.2 mm) and refresh leads 0 to 3 on the CPU,
# one line a run: the vertex-frames inside and the deepest penetration.
# Small changes of a chaotic scene: what a lead changes beyond them.
# lead_ensemble.txt: both dresses, both solvers (2-core AMD EPYC, about
# 20 s a run). The runs are docs/gpu-2026-12-25b/lag_ensemble.sh's.
VARY=--refresh-lead NAME=lead exec bash "$(dirname "$0")/../gpu-2026-12-25b/lag_ensemble.sh" "$1" "$2" "${3:-build-cpu}"
