#!/usr/bin/env bash
# Installs what is missing, builds, and drapes the shipped dress on the shipped
# Rumba dance (examples/scenes/rumba_dress.json; TRYON_SCENE=... picks another
# scene; TRYON_PNG_FRAMES=1,24,48 the frames it renders): results go to out/
# (an OBJ sequence, drape.glb, PNG previews, metrics.csv and summary.txt). Uses the
# CUDA backend where a GPU is present, the CPU backend elsewhere.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${TRYON_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target tryon-drape
backend=cpu
nvidia-smi -L >/dev/null 2>&1 && [ -x "$build/examples/tryon-drape" ] && backend=auto
scene=${TRYON_SCENE:-examples/scenes/rumba_dress.json}
"$build/examples/tryon-drape" --scene "$scene" --backend "$backend" --out out --metrics-csv out/metrics.csv \
  --gltf out/drape.glb --png-frames "${TRYON_PNG_FRAMES:-1,60,120}" "$@"
