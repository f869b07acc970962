#!/usr/bin/env bash
# Soak: the shipped Rumba scene looped (the dance back and forth) for
# SOAK_FRAMES frames (default 10000) on one backend, then a report of NaN,
# the worst strain and penetration, memory over the run and time per frame
# over the run (scripts/soak_report.py). Not part of the test suite. The run
# is bounded by SOAK_TIMEOUT seconds (default 3600).
#   bash scripts/soak.sh cpu|cuda [extra tryon-drape flags]
set -euo pipefail
cd "$(dirname "$0")/.."
backend=${1:-cpu}
shift || true
frames=${SOAK_FRAMES:-10000}
build=${TRYON_BUILD_DIR:-build}
out=${SOAK_OUT:-out-soak}
if [ -z "${TRYON_SKIP_BUILD:-}" ]; then
  bash scripts/setup.sh
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target tryon-drape
fi
mkdir -p "$out"
csv="$out/soak_$backend.csv"
# tryon-drape's own checks (the explosion check among them) may fail on a long
# run; the report below is made either way, and says so.
set +e
timeout "${SOAK_TIMEOUT:-3600}" "$build/examples/tryon-drape" --scene examples/scenes/rumba_dress.json \
  --backend "$backend" --loop "$frames" --no-frames --out "$out" --metrics-csv "$csv" "$@" > "$out/soak_$backend.txt"
drape=$?
set -e
echo "tryon-drape exit status $drape (0: its checks passed; 1: a check failed; 124: SOAK_TIMEOUT)" | tee -a "$out/soak_$backend.txt"
python3 scripts/soak_report.py "$csv" | tee -a "$out/soak_$backend.txt"
