#!/usr/bin/env bash
# A short, bounded fuzzing run: builds the libFuzzer targets of tests/fuzz
# with clang (ASan + UBSan) and runs each for FUZZ_SECONDS (default 25; four
# targets, so under 2 minutes) from a copy of its seed corpus in
# tests/fuzz/corpus. Prints the executions per target; exits 1 on a finding,
# whose input is left in $FUZZ_WORK/crash-<target>-*.
set -euo pipefail
cd "$(dirname "$0")/.."
TRYON_EXTRA_PACKAGES="clang libclang-rt-14-dev" bash scripts/setup.sh
seconds=${FUZZ_SECONDS:-25}
build=${TRYON_FUZZ_BUILD_DIR:-build-fuzz}
work=${FUZZ_WORK:-$build/work}
CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRYON_FUZZ=ON -DTRYON_CUDA=OFF \
  -DTRYON_BUILD_TESTS=OFF -DTRYON_BUILD_BENCH=OFF -DTRYON_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build" -j2
status=0
printf '%-8s %12s %10s  %s\n' target executions corpus result
for t in obj ply gltf scene; do
  rm -rf "$work/$t" && mkdir -p "$work/$t" && cp tests/fuzz/corpus/$t/* "$work/$t/"
  log="$work/$t.log"
  if "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$work/crash-$t-" "$work/$t" >"$log" 2>&1; then
    result=ok
  else
    result="FINDING (see $log)"
    status=1
  fi
  runs=$(grep -oE '^Done [0-9]+ runs' "$log" | grep -oE '[0-9]+' || echo "?")
  printf '%-8s %12s %10s  %s\n' "$t" "$runs" "$(ls "$work/$t" | wc -l)" "$result"
done
exit $status
