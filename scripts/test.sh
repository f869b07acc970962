#!/usr/bin/env bash
# Installs what is missing, builds everything (the CUDA backend too, where
# nvcc is found) and runs the whole test suite. The `cuda` tests run only
# where a GPU is present; elsewhere they are excluded by label, and said so.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
bash scripts/setup.sh
build=${TRYON_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
exclude=()
if ! nvidia-smi -L >/dev/null 2>&1; then
  echo "test: no GPU here, so the tests labelled cuda are excluded (they were compiled)"
  exclude=(-LE cuda)
fi
(cd "$build" && ctest --output-on-failure -j2 "${exclude[@]}")

# The CPU tests again, built with AddressSanitizer and UndefinedBehaviorSanitizer:
# any report fails the run. TRYON_SANITIZE=0 leaves this out.
if [ "${TRYON_SANITIZE:-1}" = 1 ]; then
  san=${build}-sanitize
  cmake -S . -B "$san" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRYON_CUDA=OFF -DTRYON_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  cmake --build "$san" -j2
  (cd "$san" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
     LSAN_OPTIONS=suppressions="$root/tests/lsan.supp" \
     ctest --output-on-failure -j2 -E downstream_package)
fi

# A short fuzzing run of the file readers (clang, libFuzzer; ~1 minute).
# TRYON_FUZZ=0 leaves this out.
if [ "${TRYON_FUZZ:-1}" = 1 ]; then
  FUZZ_SECONDS=${FUZZ_SECONDS:-15} TRYON_FUZZ_BUILD_DIR=${build}-fuzz bash scripts/fuzz.sh
fi
