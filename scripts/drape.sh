#!/usr/bin/env bash
# Installs what is missing, builds, and drapes the shipped dress on the shipped
# Rumba dance: results go to out/ (an OBJ sequence and summary.txt). Uses the
# CUDA backend where a GPU is present, the CPU backend elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${TRYON_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target tryon-drape
backend=cpu
nvidia-smi -L >/dev/null 2>&1 && [ -x "$build/examples/tryon-drape" ] && backend=auto
"$build/examples/tryon-drape" --body-sequence "$build/data/rumba" --garment "$build/data/dress_knife_drape.obj" \
  --garment-vertices 15656 --garment-offset 0,0.75,0 --stitches "$build/data/dress_knife_stage.obj" --weld 0 \
  --attach-within 0.003 --attach-above 1.1 \
  --backend "$backend" --out out --metrics-csv out/metrics.csv --gltf out/drape.glb --png-frames 1,60,120 "$@"
