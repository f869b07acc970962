#!/usr/bin/env bash
# A plain run of the cuda tests built off the device (no sanitizer), then the
# single-garment Jacobi rows of head against f77e5aa (bench19.sh, one round).
set -u
L=$PWD/.prebuilt
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$L:/tmp/deps/usr/lib/x86_64-linux-gnu
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
start=$(date +%s)
timeout ${TEST_LIMIT:-150} $L/test_cuda --durations yes > $OUT/test_cuda.txt 2>&1; echo "test_cuda: exit $? ($(( $(date +%s) - start )) s)"
grep -E "^[0-9.]+ s:|passed|failed|FAILED" $OUT/test_cuda.txt | tail -40
timeout 40 $L/test_cuda_backend > $OUT/test_cuda_backend.txt 2>&1; echo "test_cuda_backend: exit $?"; tail -2 $OUT/test_cuda_backend.txt
unset LD_LIBRARY_PATH
ROUNDS=1 FILTER='BM_RumbaFrame/garment:[01]/fused:0/jacobi:1' BENCH_TIMEOUT=30 bash $L/bench19.sh
echo "(all done at $(( $(date +%s) - start )) s)"
