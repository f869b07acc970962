#!/usr/bin/env bash
# Run 52, one call (about 300 s; not run yet): racecheck of the two
# cluster-path cases that runs 48, 49 and 51 stopped at their limits ("the
# fused and multi-kernel paths agree", "a garment too large for a block"),
# with every kernel that has shared memory instrumented (fused_kernel, CUB,
# for_each_chunks) and the cluster kernel not: it has no shared memory, the
# one kind racecheck checks, and instrumented it ran each case past 540 s
# (run 51). The cluster kernel passed racecheck instrumented in the two
# cluster-path cases that finished (runs 47 and 48). Build .prebuilt/shared
# (build/'s library, test_cuda and test_cuda_backend) and .deps first; carry
# both.
set -u
source docs/gpu-2026-12-22/device_setup.sh  # R, M, D, start; /work/main, .deps, the scene
N=$R/.prebuilt/shared
export LD_LIBRARY_PATH=$N:$D
export TEST_CUDA=$N/test_cuda TEST_CUDA_BACKEND=$N/test_cuda_backend PLAIN=0 MEMCHECK_MATCH='^$'
export RACECHECK_KERNELS='fused_kernel cub for_each_chunks'
export RACECHECK_MATCH='fused and multi-kernel paths agree|too large for a block'
export JOBS=2 LIMIT=${LIMIT:-500} TOTAL=${TOTAL:-510}
bash scripts/gpu_sanitize_all.sh > $OUT/sweep.log 2>&1
grep -vE '^NOT ' $OUT/sweep.log | cut -c1-260
