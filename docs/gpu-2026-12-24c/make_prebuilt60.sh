#!/usr/bin/env bash
# Makes what run60.sh carries, in /work/main: .deps; .prebuilt/main
# (36fe7c1's library, test_cuda and bench_cuda, Release, sm_90) and
# .prebuilt/t1024 (the same with batch-1024-threads.patch, merged since
# a484481). Both are built in worktrees of 36fe7c1, at /tmp/main and
# /tmp/t1024, whose binaries name /tmp/NAME/build/data: run60.sh links
# them to the tree on the device. About 5 minutes on this 2-core machine
# with the packages in place.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
bash scripts/setup.sh
bash scripts/fetch_gpu_deps.sh > /dev/null
bash docs/gpu-2026-12-24c/make_prebuilt_patch.sh main none 36fe7c1
bash docs/gpu-2026-12-24c/make_prebuilt_patch.sh t1024 docs/gpu-2026-12-24c/batch-1024-threads.patch 36fe7c1
du -sh .prebuilt/main .prebuilt/t1024 .deps
