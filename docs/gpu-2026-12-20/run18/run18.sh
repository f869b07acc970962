#!/usr/bin/env bash
# Run 18: every cuda test case under memcheck and racecheck, one process
# each (scripts/gpu_sanitize_all.sh), on tests built off the device and
# carried in .prebuilt; memcheck only on the cluster-path and fused cases
# (run 16 memchecked all on the shipped code); the small cluster case also
# under racecheck at a cluster of 8 blocks, and run plainly to print the
# size granted.
set -u
L=$PWD/.prebuilt
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$L:/tmp/deps/usr/lib/x86_64-linux-gnu
C25='cuda: a small fused single garment for racecheck'
export TEST_CUDA=$L/test_cuda TEST_CUDA_BACKEND=$L/test_cuda_backend JOBS=${JOBS:-16} TOTAL=${TOTAL:-380} LONG_LIMIT=${LONG_LIMIT:-375}
export MEMCHECK_MATCH=${MEMCHECK_MATCH:-cluster|fused|too large} FIRST=${FIRST:-cluster|fused|too large}
export EXTRA="granted|plain||$C25
race25-cap8|racecheck|TRYON_CUDA_CLUSTER_BLOCKS=8|$C25"
bash scripts/gpu_sanitize_all.sh
grep -A3 'cluster_blocks() >= 1' /tmp/tryon-sanitize-logs/granted.log | head -4
