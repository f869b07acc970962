#!/usr/bin/env bash
# One GPU session's work in one call (fill .deps/ first: scripts/fetch_gpu_deps.sh): unpack the
# carried Debian packages, build for sm_90, run every test (cpu and cuda),
# compute-sanitizer on the cuda tests, and the GPU benchmarks. Logs go to $OUT.
set -uo pipefail
OUT=${OUT:-/tmp/tryon-gpu-out}
mkdir -p "$OUT" /tmp/deps
for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export CMAKE_PREFIX_PATH=/tmp/deps/usr
export LD_LIBRARY_PATH=/tmp/deps/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv | tee "$OUT/gpu.txt"
cmake -S . -B build-gpu -DTRYON_CUDA=ON -DTRYON_CUDA_ARCHITECTURES=90 -DTRYON_BENCH_EMBREE=OFF \
  -DTRYON_BUILD_EXAMPLES=ON > "$OUT/configure.log" 2>&1 || { tail -30 "$OUT/configure.log"; exit 1; }
targets=()
# QUICK=1: only the cuda tests and the GPU drape (for a short lease).
[ "${QUICK:-0}" = 1 ] && targets=(--target test_cuda tryon-drape)
cmake --build build-gpu -j16 "${targets[@]}" > "$OUT/build.log" 2>&1 || { grep -E "error" -A3 "$OUT/build.log" | head -40; exit 1; }
if [ "${QUICK:-0}" = 1 ]; then
  build-gpu/tests/test_cuda > "$OUT/test_cuda.log" 2>&1; echo "test_cuda: exit $?"; tail -4 "$OUT/test_cuda.log"
fi
# The shipped scene on the GPU, with its quality summary.
drape() {
  build-gpu/examples/tryon-drape --body-sequence build-gpu/data/rumba --garment build-gpu/data/dress_knife_drape.obj \
    --garment-vertices 15656 --garment-offset 0,0.75,0 --stitches build-gpu/data/dress_knife_stage.obj --weld 0 \
    --attach-within 0.003 --attach-above 1.1 \
    --backend cuda --out /tmp/drape-out --metrics-csv "$OUT/rumba_gpu.csv" > "$OUT/rumba_gpu.txt" 2>/dev/null
  echo "tryon-drape on the GPU: exit $?"; cat "$OUT/rumba_gpu.txt"
}
if [ "${QUICK:-0}" = 1 ]; then drape; exit 0; fi
if [ "${BENCH_ONLY:-0}" = 1 ]; then
  drape
  build-gpu/bench/bench_cuda --benchmark_repetitions=5 --benchmark_report_aggregates_only=true > "$OUT/bench_cuda.txt" 2>&1
  grep -E "median|device|what" "$OUT/bench_cuda.txt"
  exit 0
fi
(cd build-gpu && ctest -j4 --output-on-failure > "$OUT/ctest.log" 2>&1)
grep -E "tests passed|Failed|\*\*\*" "$OUT/ctest.log" | head -20
T=build-gpu/tests/test_cuda
for tool in memcheck racecheck synccheck; do
  timeout 240 compute-sanitizer --tool $tool --error-exitcode 9 $T "${SANITIZE_CASES:-cuda: the GPU agrees with the CPU backend}" \
    > "$OUT/sanitizer-$tool.log" 2>&1
  echo "compute-sanitizer $tool: exit $? ($(grep -E 'ERROR SUMMARY' "$OUT/sanitizer-$tool.log" | tail -1))"
done
timeout 240 build-gpu/bench/bench_cuda --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$OUT/bench_cuda.json" --benchmark_out_format=json > "$OUT/bench_cuda.txt" 2>&1
grep -E "median|device|what" "$OUT/bench_cuda.txt"
