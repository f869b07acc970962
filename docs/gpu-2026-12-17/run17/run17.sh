#!/usr/bin/env bash
# Run 17: the sanitizers on the tests built off the device (.prebuilt) while
# the device builds its own; then tests, benches. Logs in $OUT.
set -u
R=$OUT
L=$PWD/.prebuilt
probe() { LD_LIBRARY_PATH=$L:/tmp/deps/usr/lib/x86_64-linux-gnu timeout 60 $L/test_cuda 'cuda: results do not depend on programmatic dependent launch' 2>&1 | tail -2; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
start=$(date +%s)
echo "== prebuilt probe: $(probe | tr '\n' ' ')"
(STEPS=build bash scripts/gpu_fast.sh > /tmp/build17.txt 2>&1; echo "(build done at $(( $(date +%s) - start )) s)" >> /tmp/build17.txt) &
if probe | grep -q 'All tests passed'; then
  export TEST_CUDA=$L/test_cuda TEST_CUDA_BACKEND=$L/test_cuda_backend LD_LIBRARY_PATH=$L
  echo "== sanitizers on the prebuilt tests"
  STEPS=sanitize SANITIZE_TOOLS=memcheck MEMCHECK_CASES='[cuda]' SANITIZE_JOBS=13 SANITIZE_TIMEOUT=150 bash scripts/gpu_fast.sh 2>&1 | grep -v '^NVIDIA' | sort -n | tail -40
  echo "(memcheck done at $(( $(date +%s) - start )) s)"
  STEPS=sanitize SANITIZE_TOOLS=racecheck RACECHECK_CASES='[cuda]' RACECHECK_KERNELS='fused_kernel cub' SANITIZE_JOBS=14 SANITIZE_TIMEOUT=${RACE_TIMEOUT:-330} bash scripts/gpu_fast.sh 2>&1 | grep -v '^NVIDIA' | sort -n | tail -40
  echo "(racecheck done at $(( $(date +%s) - start )) s)"
  unset TEST_CUDA TEST_CUDA_BACKEND
  cp /tmp/tryon-gpu-logs/sanitizer-* /tmp/tryon-gpu-logs/cases-* $R/ 2>/dev/null
fi
wait
cat /tmp/build17.txt
STEPS="test bench" BENCH_FILTER="${BENCH_FILTER}" BENCH_TIMEOUT=200 bash scripts/gpu_fast.sh 2>&1
echo "(all done at $(( $(date +%s) - start )) s)"
