#!/usr/bin/env bash
# Run 57 (about 30 s): the whole test_cuda of main since 321830a, where a
# garment (body) equal to an earlier pair's is built once and a batch's
# distinct garments are built on the host's threads. From DIR (default
# .prebuilt/head: build/'s test_cuda and libtryon_cuda.so; make_prebuilt53.sh's
# .prebuilt/shared is the same, built from the checkout's HEAD). Carry DIR
# and .deps.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start; /work/main, .deps, the scene
P=$R/${DIR:-.prebuilt/head}
export LD_LIBRARY_PATH=$P:$D
timeout 100 $P/test_cuda > $OUT/test_cuda.log 2>&1
echo "test_cuda: exit $?, $(( $(date +%s) - start )) s: $(tail -2 $OUT/test_cuda.log | tr '\n' ' ')"
