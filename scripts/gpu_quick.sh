#!/usr/bin/env bash
# A short GPU check for a nearly spent lease: build test_cuda and tryon-drape,
# run the cuda tests and the Rumba and CesiumMan scenes on the GPU.
set -uo pipefail
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export CMAKE_PREFIX_PATH=/tmp/deps/usr LD_LIBRARY_PATH=/tmp/deps/usr/lib/x86_64-linux-gnu CPATH=/tmp/deps/usr/include
nvidia-smi --query-gpu=name --format=csv,noheader
cmake -S . -B build-gpu -DTRYON_CUDA=ON -DTRYON_CUDA_ARCHITECTURES=90 -DTRYON_BENCH_EMBREE=OFF -DTRYON_BUILD_BENCH=OFF > /dev/null 2>&1
cmake --build build-gpu -j16 --target test_cuda tryon-drape > $OUT/build.log 2>&1 || { tail -20 $OUT/build.log; exit 1; }
timeout 60 build-gpu/tests/test_cuda 2>&1 | tail -2
for s in rumba_dress cesiumman_skirt; do timeout 30 build-gpu/examples/tryon-drape --scene examples/scenes/$s.json --backend cuda --no-frames --out /tmp/o 2>/dev/null | grep -E 'device|time per|inside|penetration|strain|gap|fastest|NaN|within|checks'; done
