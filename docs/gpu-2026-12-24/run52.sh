#!/usr/bin/env bash
# Run 52, one call (about 300 s; not run yet): racecheck of the two
# cluster-path cases that runs 48, 49 and 51 stopped at their limits ("the
# fused and multi-kernel paths agree", "a garment too large for a block"),
# with every kernel that has shared memory instrumented (fused_kernel, CUB,
# for_each_chunks) and the cluster kernel not: it has no shared memory, the
# one kind racecheck checks, and instrumented it ran each case past 540 s
# (run 51). The cluster kernel passed racecheck instrumented in the two
# cluster-path cases that finished (runs 47 and 48). It is run51.sh with
# that kernel list. Build .prebuilt/shared (build/'s library, test_cuda and
# test_cuda_backend) and .deps first; carry both.
set -u
RACECHECK_KERNELS='fused_kernel cub for_each_chunks' LIMIT=${LIMIT:-500} TOTAL=${TOTAL:-510} \
  bash docs/gpu-2026-12-22b/run51.sh
