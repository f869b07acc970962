#!/bin/bash
# bash docs/gpu-2026-12-25b/lag_ensemble.sh SCENE SOLVER [BUILD_DIR [EXTRA...]],
# in the repository root: SCENE (examples/scenes/*.json) with SOLVER at
# three thicknesses (3.8, 4.0 and 4.2 mm) and first-query lags 0 to 3 on the
# CPU, one line a run: the vertex-frames inside and the deepest
# penetration. EXTRA: more tryon-drape options (--refresh-lead 1).
# Environment: LAGS, other values ("4 5 6"); VARY and NAME, another option
# to vary and its name in the lines (lead_ensemble.sh: --refresh-lead,
# lead). lag_ensemble.txt: what it printed (2-core AMD EPYC, about 20 s a
# run).
SC=$1 SOL=$2 B=${3:-build-cpu}
shift $(( $# < 3 ? $# : 3 ))
VARY=${VARY:---first-query-lag} NAME=${NAME:-lag}
for T in 0.0038 0.0040 0.0042; do for L in ${LAGS:-0 1 2 3}; do
  f=$(mktemp)
  "$B"/examples/tryon-drape --scene examples/scenes/$SC --backend cpu --no-frames --solver $SOL --thickness $T \
    $VARY $L "$@" --metrics-csv $f > /dev/null 2>&1 || echo "failed: thickness $T $NAME $L"
  python3 - "$f" "$SC $SOL $* thickness $T $NAME $L" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print('%s: vf %d deepest %.2f mm' % (sys.argv[2], sum(int(r['inside']) for r in rows),
                                      1000 * max(float(r['max_depth_m']) for r in rows)))
PY
  rm -f $f
done; done
