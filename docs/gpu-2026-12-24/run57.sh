#!/usr/bin/env bash
# Run 57 (about 30 s): the whole test_cuda of main since 321830a, where a
# garment (body) equal to an earlier pair's is built once and a batch's
# distinct garments are built on the host's threads. From DIR (default
# .prebuilt/head: build/'s test_cuda and libtryon_cuda.so; make_prebuilt53.sh's
# .prebuilt/shared is the same, built from the checkout's HEAD). Carry DIR
# and .deps.
set -u
R=$(pwd -P) M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run57: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
P=$R/${DIR:-.prebuilt/head}
export LD_LIBRARY_PATH=$P:/tmp/deps/usr/lib/x86_64-linux-gnu
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
start=$(date +%s)
timeout 100 $P/test_cuda > $OUT/test_cuda.log 2>&1
echo "test_cuda: exit $?, $(( $(date +%s) - start )) s: $(tail -2 $OUT/test_cuda.log | tr '\n' ' ')"
