#!/usr/bin/env bash
# Run 18: every cuda test case under memcheck and racecheck, one process
# each (scripts/gpu_sanitize_all.sh), on tests built off the device and
# carried in .prebuilt; the cluster-path cases also at capped cluster sizes.
set -u
L=$PWD/.prebuilt
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$L:/tmp/deps/usr/lib/x86_64-linux-gnu
C25='cuda: a small fused single garment for racecheck'
C16='cuda: the fused and multi-kernel paths agree'
C22='cuda: a garment too large for a block'
export TEST_CUDA=$L/test_cuda TEST_CUDA_BACKEND=$L/test_cuda_backend JOBS=${JOBS:-16} TOTAL=${TOTAL:-380} LONG_LIMIT=${LONG_LIMIT:-375}
export MEMCHECK_MATCH=${MEMCHECK_MATCH:-cluster|fused|too large} FIRST=${FIRST:-cluster|fused|too large}
export EXTRA="granted|plain||$C25
race25-cap8|racecheck|TRYON_CUDA_CLUSTER_BLOCKS=8|$C25"
bash scripts/gpu_sanitize_all.sh
grep -A3 'cluster_blocks() >= 1' /tmp/tryon-sanitize-logs/granted.log | head -4
