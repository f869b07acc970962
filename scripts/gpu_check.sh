#!/usr/bin/env bash
# One GPU session's work, in two calls of the device tool (fill .deps/ first:
# scripts/fetch_gpu_deps.sh, and carry it). Logs go to $OUT.
#   STAGE=test: build for sm_90, run every test (cpu and cuda), then
#               compute-sanitizer memcheck, racecheck and synccheck on the
#               cuda tests (SANITIZE_CASES picks them; default all).
#   STAGE=run:  the GPU benchmarks, the shipped scenes on the GPU with their
#               quality summaries, and a soak (SOAK_FRAMES, default 10000).
#   STAGE=all:  both in one call, the most needed first, each step bounded:
#               the cuda tests, the scenes, memcheck and racecheck, the
#               benchmarks, a soak, synccheck (for a short lease).
set -uo pipefail
OUT=${OUT:-/tmp/tryon-gpu-out}
STAGE=${STAGE:-test}
mkdir -p "$OUT" /tmp/deps
for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export CMAKE_PREFIX_PATH=/tmp/deps/usr
export LD_LIBRARY_PATH=/tmp/deps/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}
export CPATH=/tmp/deps/usr/include:${CPATH:-}
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv | tee "$OUT/gpu.txt"
if [ ! -x build-gpu/tests/test_cuda ] || [ "$STAGE" = test ]; then
  cmake -S . -B build-gpu -DTRYON_CUDA=ON -DTRYON_CUDA_ARCHITECTURES=90 -DTRYON_BENCH_EMBREE=OFF \
    -DTRYON_BUILD_EXAMPLES=ON > "$OUT/configure.log" 2>&1 || { tail -30 "$OUT/configure.log"; exit 1; }
  targets=()
  [ "$STAGE" = all ] && targets=(--target test_cuda tryon-drape bench_cuda)
  cmake --build build-gpu -j16 "${targets[@]}" > "$OUT/build.log" 2>&1 || { grep -E "error" -A3 "$OUT/build.log" | head -40; exit 1; }
  echo "build: ok"
fi
D=build-gpu/examples/tryon-drape
T=build-gpu/tests/test_cuda
scenes() {
  for scene in rumba_dress cesiumman_skirt rumba_dress_pattern; do
    timeout 100 $D --scene examples/scenes/$scene.json --backend cuda --no-frames --out /tmp/out-$scene \
      --metrics-csv "$OUT/${scene}_gpu.csv" > "$OUT/${scene}_gpu.txt" 2>/dev/null
    echo "== $scene on the GPU: exit $?"; grep -vE '^\[' "$OUT/${scene}_gpu.txt"
  done
}
sanitize() {
  timeout "${SANITIZE_TIMEOUT:-150}" compute-sanitizer --tool $1 --error-exitcode 9 $T "${SANITIZE_CASES:-[cuda]}" \
    > "$OUT/sanitizer-$1.log" 2>&1
  echo "compute-sanitizer $1: exit $? ($(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/sanitizer-$1.log" | tail -1); $(grep -E '^(All tests passed|test cases)' "$OUT/sanitizer-$1.log" | tail -1))"
}
bench() {
  timeout "${BENCH_TIMEOUT:-200}" build-gpu/bench/bench_cuda --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/bench_cuda.json" --benchmark_out_format=json > "$OUT/bench_cuda.txt" 2>&1
  grep -E "median|device|what" "$OUT/bench_cuda.txt"
}
soak() {
  SOAK_OUT="$OUT" TRYON_BUILD_DIR=build-gpu TRYON_SKIP_BUILD=1 SOAK_TIMEOUT=${SOAK_TIMEOUT:-240} \
    SOAK_FRAMES=${SOAK_FRAMES:-10000} bash scripts/soak.sh cuda > /dev/null 2>&1
  echo "== soak on the GPU: exit $?"; tail -18 "$OUT/soak_cuda.txt"
}
if [ "$STAGE" = all ]; then
  timeout 120 $T > "$OUT/test_cuda.log" 2>&1; echo "test_cuda: exit $?"; tail -3 "$OUT/test_cuda.log"
  scenes
  sanitize memcheck
  sanitize racecheck
  bench
  soak
  SANITIZE_TIMEOUT=${SYNCCHECK_TIMEOUT:-60} sanitize synccheck
  exit 0
fi
if [ "$STAGE" = test ]; then
  (cd build-gpu && ctest -j4 --output-on-failure > "$OUT/ctest.log" 2>&1)
  grep -E "tests passed|Failed|\*\*\*" "$OUT/ctest.log" | head -20
  for tool in memcheck racecheck synccheck; do sanitize $tool; done
  exit 0
fi
bench
scenes
soak
