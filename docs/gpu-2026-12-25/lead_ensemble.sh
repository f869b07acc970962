#!/bin/bash
# bash docs/gpu-2026-12-25/lead_ensemble.sh SCENE SOLVER [BUILD_DIR], in the
# repository root: SCENE (examples/scenes/*.json) with SOLVER at three
# thicknesses (3.8, 4.0 and 4.2 mm) and refresh leads 0 to 3 on the CPU,
# one line a run: the vertex-frames inside and the deepest penetration.
# Small changes of a chaotic scene: what a lead changes beyond them.
# lead_ensemble.txt: both dresses, both solvers (2-core AMD EPYC, about
# 20 s a run).
SC=$1 SOL=$2 B=${3:-build-cpu}
for T in 0.0038 0.0040 0.0042; do for L in 0 1 2 3; do
  f=$(mktemp)
  "$B"/examples/tryon-drape --scene examples/scenes/$SC --backend cpu --no-frames --solver $SOL --thickness $T \
    --refresh-lead $L --metrics-csv $f > /dev/null 2>&1 || echo "failed: thickness $T lead $L"
  python3 - "$f" "$SC $SOL thickness $T lead $L" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print('%s: vf %d deepest %.2f mm' % (sys.argv[2], sum(int(r['inside']) for r in rows),
                                      1000 * max(float(r['max_depth_m']) for r in rows)))
PY
  rm -f $f
done; done
