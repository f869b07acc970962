#!/usr/bin/env bash
# compute-sanitizer over every `cuda` test case in one device call: memcheck
# (graphs on) and racecheck (TRYON_CUDA_GRAPHS=0: plain launches), each case
# in its own process, JOBS at a time, the slowest first; test_cuda_backend
# whole under each tool; and the whole test_cuda once without a sanitizer.
# Prints one line a process and a count of the verdicts; logs in
# $OUT/sanitize-logs.tgz.
#   TEST_CUDA, TEST_CUDA_BACKEND  the test binaries (default build-gpu/tests/;
#       a build from elsewhere needs its libtryon_cuda.so on LD_LIBRARY_PATH)
#   RACECHECK_KERNELS  substrings of the kernel names racecheck instruments
#       (default "fused_kernel cub for_each_chunks": the kernels with shared
#       memory, the one kind of memory racecheck checks; the shared_kernels
#       step of scripts/gpu_fast.sh lists them. The cluster kernel has none,
#       and instrumented it runs a cluster-path case past any call's limit)
#   JOBS (default 15), LIMIT (seconds a process, default 300), LONG_LIMIT
#       (default 540) for the racecheck cases that match LONG (default the
#       Gauss-Seidel batches, whose block kernel racecheck instruments);
#       TOTAL (default 560): seconds for all of them
#   FIRST  an extended regex: the racecheck cases it matches run first,
#       after the long ones (default: none)
#   RACECHECK_MATCH, MEMCHECK_MATCH  extended regexes: racecheck, memcheck
#       only the cases each matches (default ".": all, and test_cuda_backend)
#   SKIP  an extended regex: racecheck leaves out the cases it matches
#   The cases left out are printed as "NOT RACECHECKED/MEMCHECKED".
#   EXTRA  more processes, one a line: "LOG|TOOL|ENV|CASE" (TOOL memcheck,
#       racecheck or plain; ENV one VAR=value or empty)
#   PLAIN  0: leave out the plain run of the whole test_cuda (default 1)
set -u
T=${TEST_CUDA:-build-gpu/tests/test_cuda}
TB=${TEST_CUDA_BACKEND:-build-gpu/tests/test_cuda_backend}
JOBS=${JOBS:-15}
LIMIT=${LIMIT:-300}
LONG_LIMIT=${LONG_LIMIT:-540}
TOTAL=${TOTAL:-560}
LONG=${LONG:-batch equals single runs, Gauss-Seidel}
RACECHECK_KERNELS=${RACECHECK_KERNELS:-fused_kernel cub for_each_chunks}
RACECHECK_MATCH=${RACECHECK_MATCH:-.}
MEMCHECK_MATCH=${MEMCHECK_MATCH:-.}
FIRST=${FIRST:-^$}
SKIP=${SKIP:-^$}
OUT=${OUT:-/tmp/tryon-sanitize}
LOGS=/tmp/tryon-sanitize-logs
rm -rf "$LOGS"; mkdir -p "$LOGS" "$OUT"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
compute-sanitizer --version | tail -1

# run_one LOG TOOL LIMIT ENV CASE: one process; CASE empty runs the whole
# binary ("backend": test_cuda_backend).
run_one() {
  local log=$1 tool=$2 limit=$3 env=$4 name=$5 cmd=() graphs=1 start
  [ "$tool" = racecheck ] && graphs=0
  case $tool in
    plain) ;;
    memcheck) cmd=(compute-sanitizer --tool memcheck --error-exitcode 9) ;;
    racecheck)
      cmd=(compute-sanitizer --tool racecheck --error-exitcode 9)
      for k in $RACECHECK_KERNELS; do cmd+=(--kernel-name "kns=$k"); done ;;
  esac
  if [ "$name" = backend ]; then cmd+=("$TB"); else cmd+=("$T"); fi
  # Catch reads a comma in a name as "or": escape them.
  [ -n "$name" ] && [ "$name" != backend ] && cmd+=("${name//,/\\,}")
  [ "$tool" = plain ] && [ -n "$name" ] && cmd+=(-s)  # -s: every assertion's values
  start=$(date +%s)
  env TRYON_CUDA_GRAPHS=$graphs $env timeout "$limit" "${cmd[@]}" > "$LOGS/$log.log" 2>&1
  local rc=$? verdict
  verdict=$(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY|Internal Sanitizer' "$LOGS/$log.log" | sed 's/^=* *//' | tr '\n' ' ')
  verdict+=$(grep -E '^(All tests passed|test cases:)' "$LOGS/$log.log" | tail -1)
  [ $rc = 124 ] && verdict+=" STOPPED BY THE ${limit} s LIMIT"
  echo "$log|$tool|$env|exit $rc|$(( $(date +%s) - start )) s|$verdict|${name:-all}"
}
export -f run_one
export T TB RACECHECK_KERNELS LOGS

# The job list, "LOG|TOOL|LIMIT|ENV|CASE" a line: the long racecheck cases
# first, then the other racecheck cases, the memcheck cases, the extras.
mapfile -t cases < <("$T" '[cuda]' --list-test-names-only | grep -v '^$')
racechecked() { grep -qE -- "$RACECHECK_MATCH" <<< "$1" && ! grep -qE -- "$SKIP" <<< "$1"; }
jobs=$LOGS/jobs.txt
: > "$jobs"
for i in "${!cases[@]}"; do
  [[ ${cases[$i]} == *"$LONG"* ]] && racechecked "${cases[$i]}" &&
    echo "racecheck-$((i + 1))|racecheck|$LONG_LIMIT||${cases[$i]}" >> "$jobs"
done
[ "${PLAIN:-1}" = 0 ] || echo "plain-all|plain|$LIMIT||" >> "$jobs"
# The other racecheck cases, those that match FIRST ahead of the rest.
for first in 1 0; do
  for i in "${!cases[@]}"; do
    [[ ${cases[$i]} == *"$LONG"* ]] && continue
    racechecked "${cases[$i]}" || continue
    if grep -qE -- "$FIRST" <<< "${cases[$i]}"; then m=1; else m=0; fi
    [ $m = $first ] && echo "racecheck-$((i + 1))|racecheck|$LIMIT||${cases[$i]}" >> "$jobs"
  done
done
[ "$RACECHECK_MATCH" = . ] && echo "racecheck-backend|racecheck|$LIMIT||backend" >> "$jobs"
for i in "${!cases[@]}"; do
  grep -qE -- "$MEMCHECK_MATCH" <<< "${cases[$i]}" && echo "memcheck-$((i + 1))|memcheck|$LIMIT||${cases[$i]}" >> "$jobs"
done
[ "$MEMCHECK_MATCH" = . ] && echo "memcheck-backend|memcheck|$LIMIT||backend" >> "$jobs"
while IFS='|' read -r log tool env name; do
  [ -n "$log" ] && echo "$log|$tool|$LIMIT|$env|$name" >> "$jobs"
done <<< "${EXTRA:-}"
echo "$(wc -l < "$jobs") processes, $JOBS at a time; racecheck instruments: $RACECHECK_KERNELS"
# Name what was left out, so a narrowed pass never reads as the whole set.
for c in "${cases[@]}"; do
  racechecked "$c" || echo "NOT RACECHECKED (RACECHECK_MATCH, SKIP): $c"
  grep -qE -- "$MEMCHECK_MATCH" <<< "$c" || echo "NOT MEMCHECKED (MEMCHECK_MATCH): $c"
done
[ "$RACECHECK_MATCH" = . ] || echo "NOT RACECHECKED (RACECHECK_MATCH): test_cuda_backend"
[ "$MEMCHECK_MATCH" = . ] || echo "NOT MEMCHECKED (MEMCHECK_MATCH): test_cuda_backend"

start=$(date +%s)
timeout "$TOTAL" xargs -a "$jobs" -P "$JOBS" -d '\n' -n 1 \
  bash -c 'IFS="|" read -r l t s e n <<< "$1"; run_one "$l" "$t" "$s" "$e" "$n"' _ | tee "$LOGS/summary.txt"
echo "(ended after $(( $(date +%s) - start )) s)"
while IFS='|' read -r log rest; do
  grep -q "^$log|" "$LOGS/summary.txt" || echo "$log: not finished within TOTAL=$TOTAL s ($rest)"
done < "$jobs"
echo "$(grep -cE 'SUMMARY: 0 (errors|hazards)' "$LOGS/summary.txt") of $(grep -cvE '^[^|]*[|]plain[|]' "$LOGS/summary.txt") sanitized processes report 0 errors;" \
  "$(grep -c '|exit 0|' "$LOGS/summary.txt") of $(wc -l < "$LOGS/summary.txt") processes (of $(wc -l < "$jobs")) exit 0"
tar -czf "$OUT/sanitize-logs.tgz" -C "$LOGS" .
