#!/usr/bin/env bash
# Takes apart racecheck's failure on the cluster path (run 17: "Internal
# Sanitizer Error: The Sanitizer failed to handle a hardware exception" and
# an illegal address in the three cases that run the cluster kernel, with
# only fused_kernel and CUB instrumented). In one device call, each in its
# own process and at the same time: the small cluster case without a
# sanitizer and under memcheck with graphs off, under racecheck with the
# kernel filter (graphs off, graphs on), with fused_kernel alone, with no
# filter, and the larger path-agreement case; then prints one line each.
# TEST_CUDA: the test binary (default build-gpu/tests/test_cuda, from
# `STEPS=build bash scripts/gpu_fast.sh` earlier in the same call; a binary
# built elsewhere needs its libtryon_cuda.so on LD_LIBRARY_PATH); LIMIT:
# seconds a process (default 235). Logs in $OUT.
set -u
T=${TEST_CUDA:-build-gpu/tests/test_cuda}
LIMIT=${LIMIT:-235}
OUT=${OUT:-/tmp/tryon-racecheck-probe}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
SMALL='cuda: a small fused single garment for racecheck'
PATHS='cuda: the fused and multi-kernel paths agree'
FILTER=(--kernel-name kns=fused_kernel --kernel-name kns=cub)
CS=(compute-sanitizer --error-exitcode 9)
# probe LOG ENV... -- COMMAND...: runs it, then prints its exit and verdicts.
probe() {
  local log=$1; shift
  local envs=(); while [ "$1" != -- ]; do envs+=("$1"); shift; done; shift
  local start=$(date +%s)
  env "${envs[@]}" timeout "$LIMIT" "$@" > "$OUT/$log.log" 2>&1
  local rc=$?
  echo "$log: exit $rc in $(( $(date +%s) - start )) s; $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY|Internal Sanitizer' "$OUT/$log.log" | tr '\n' ' ')$(grep -E '^(All tests passed|test cases|assertions)' "$OUT/$log.log" | tr '\n' ' ')"
}
probe plain_graphs0 TRYON_CUDA_GRAPHS=0 -- "$T" "$SMALL" &
probe memcheck_graphs0 TRYON_CUDA_GRAPHS=0 -- "${CS[@]}" --tool memcheck "$T" "$SMALL" &
probe racecheck_filter_graphs0 TRYON_CUDA_GRAPHS=0 -- "${CS[@]}" --tool racecheck "${FILTER[@]}" "$T" "$SMALL" &
probe racecheck_filter_graphs1 TRYON_CUDA_GRAPHS=1 -- "${CS[@]}" --tool racecheck "${FILTER[@]}" "$T" "$SMALL" &
probe racecheck_fused_kernel_only TRYON_CUDA_GRAPHS=0 -- "${CS[@]}" --tool racecheck --kernel-name kns=fused_kernel "$T" "$SMALL" &
probe racecheck_no_filter TRYON_CUDA_GRAPHS=0 -- "${CS[@]}" --tool racecheck "$T" "$SMALL" &
probe racecheck_filter_paths TRYON_CUDA_GRAPHS=0 -- "${CS[@]}" --tool racecheck "${FILTER[@]}" "$T" "$PATHS" &
wait
