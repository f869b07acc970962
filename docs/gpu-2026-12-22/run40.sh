#!/usr/bin/env bash
# Run 40, one call (about 500 s): racecheck of the two Gauss-Seidel batch
# cases that run 39 left out (fused_kernel, CUB and the refit in chunks
# instrumented), each in its own process, up to 470 s each. Run from the
# repository root with .prebuilt/new and .deps carried (make_prebuilt38.sh).
export RACECHECK_MATCH='Gauss-Seidel, [12] block' SKIP='^$' LONG_LIMIT=${LONG_LIMIT:-470} TOTAL=${TOTAL:-480}
exec bash docs/gpu-2026-12-22/run39.sh
