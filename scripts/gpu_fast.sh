#!/usr/bin/env bash
# The GPU fast path's checks in one device call (fill .deps/ first:
# scripts/fetch_gpu_deps.sh, and carry it). STEPS picks and orders them
# (default "build test bench scenes"); each is bounded by a timeout and logs
# to $OUT/logs.tgz:
#   build     test_cuda, test_cuda_backend, bench_cuda and tryon-drape for
#             sm_90 (BUILD_TARGETS)
#   test      every cuda test case (test_cuda, then test_cuda_backend)
#   bench     bench_cuda: frames on the mannequin (fused and multi-kernel),
#             batches, LBVH builds (BENCH_FILTER), medians of 3 repetitions;
#             then BENCH_TREE_FILTER, if set, on this tree only
#   scenes    the Rumba dress on the GPU, fused and multi-kernel, each solver, with quality
#   profile   ncu's time of every kernel of PROFILE_FRAMES (default 12) frames of
#             the Rumba dress (PROFILE_FRAMES - 1 stepped), multi-kernel path,
#             each solver (PROFILE_SOLVERS), caches kept between kernels, summed by stage
#             (scripts/ncu_table.py); then one frame of a 528-pair batch
#   lbvh_profile  ncu's time of each kernel of the first LBVH builds of 1M
#             boxes, in each version (bases too)
#   sanitize  compute-sanitizer memcheck on MEMCHECK_CASES (default: the fused
#             and batch tests) and racecheck on RACECHECK_CASES (default: the
#             [racecheck] cases: a small skinned batch, every phase of the
#             block kernel, and a small garment on the cluster path), with
#             TRYON_CUDA_GRAPHS=0 for racecheck (plain launches); SANITIZE_TOOLS
#             picks the tools (default "memcheck racecheck"); SANITIZE_JOBS > 1
#             runs each test case in its own process, that many at a time;
#             RACECHECK_KERNELS (substrings of kernel names, spaces between)
#             has racecheck instrument only the kernels named (racecheck
#             checks shared memory alone, so the others cannot have a hazard
#             it reports; step shared_kernels lists which kernels have any);
#             then test_cuda_backend, whole, under each tool
#   shared_kernels  every kernel of libtryon_cuda.so (what test_cuda runs)
#             with static shared memory (cuobjdump), and whether
#             RACECHECK_KERNELS names it
# Base versions to compare with, in the same call on the same card: unpack
# each into .base/, .base2/ or .base3/ (`mkdir -p .base && git archive COMMIT
# | tar -x -C .base`; without data/, this tree's is linked in) and carry
# them too; `build` then also builds their bench_cuda, and `bench` runs the
# bases' and this tree's in turn with the same filter.
set -uo pipefail
# The logs go to /tmp/tryon-gpu-logs, and after each step into $OUT/logs.tgz (the device
# tool brings back few files).
RESULT=${OUT:-/tmp/tryon-gpu-out}
OUT=/tmp/tryon-gpu-logs
STEPS=${STEPS:-build test bench scenes}
mkdir -p "$OUT" "$RESULT" /tmp/deps
for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export CMAKE_PREFIX_PATH=/tmp/deps/usr
export LD_LIBRARY_PATH=/tmp/deps/usr/lib/x86_64-linux-gnu:${LD_LIBRARY_PATH:-}
export CPATH=/tmp/deps/usr/include:${CPATH:-}
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$OUT/gpu.txt"
# TEST_CUDA, TEST_CUDA_BACKEND: other builds of the tests to run (test and
# sanitize steps), such as ones built on another machine and carried.
T=${TEST_CUDA:-build-gpu/tests/test_cuda}
TB=${TEST_CUDA_BACKEND:-build-gpu/tests/test_cuda_backend}
# The tool's verdict and the test's, from a compute-sanitizer log.
sanitizer_summary() {
  echo "$(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$1" | tail -1); $(grep -E '^(All tests passed|test cases)' "$1" | tail -1)"
}
# sanitize_case TOOL GRAPHS "INDEX NAME": one test case under the tool,
# logged to $OUT/sanitizer-TOOL-INDEX.log (Catch reads a comma in a name as
# "or", so commas are escaped).
sanitize_case() {
  local index=${3%% *} name=${3#* } filters=()
  if [ "$1" = racecheck ]; then for k in ${RACECHECK_KERNELS:-}; do filters+=(--kernel-name "kns=$k"); done; fi
  TRYON_CUDA_GRAPHS=$2 compute-sanitizer --tool "$1" "${filters[@]}" --error-exitcode 9 "$T" "${name//,/\\,}" \
    > "$OUT/sanitizer-$1-$index.log" 2>&1
  local rc=$?
  echo $rc > "$OUT/sanitizer-$1-$index.rc"  # written only by a run that ended
  echo "  $index exit $rc ($(sanitizer_summary "$OUT/sanitizer-$1-$index.log")): $name"
}
export -f sanitizer_summary
D=build-gpu/examples/tryon-drape
BASES=$(for b in .base .base2 .base3; do [ -f $b/CMakeLists.txt ] && echo $b; done)
# The build folders with a bench_cuda, bases first; a log name for each.
bench_versions() {
  for b in $BASES; do [ -x $b/build-gpu/bench/bench_cuda ] && echo $b/build-gpu; done
  echo build-gpu
}
bench_name() { [ "$1" = build-gpu ] && echo bench_cuda || echo "bench_cuda_${1%%/*}" | sed 's/_\./_/'; }
for step in $STEPS; do
  start=$(date +%s)
  case $step in
    build)
      cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DTRYON_CUDA=ON -DTRYON_CUDA_ARCHITECTURES=90 \
        -DTRYON_BENCH_EMBREE=OFF > "$OUT/configure.log" 2>&1 || { tail -20 "$OUT/configure.log"; exit 1; }
      for b in $BASES; do
        [ -e $b/data ] || ln -s "$PWD/data" $b/data
        (cmake -S $b -B $b/build-gpu -DCMAKE_BUILD_TYPE=Release -DTRYON_CUDA=ON -DTRYON_CUDA_ARCHITECTURES=90 \
          -DTRYON_BENCH_EMBREE=OFF > "$OUT/configure$b.log" 2>&1 &&
          timeout 300 cmake --build $b/build-gpu -j8 --target bench_cuda > "$OUT/build$b.log" 2>&1) &
      done
      timeout 300 cmake --build build-gpu -j16 --target ${BUILD_TARGETS:-test_cuda test_cuda_backend bench_cuda tryon-drape example_drape_batch} > "$OUT/build.log" 2>&1 ||
        { grep -E "error" -A3 "$OUT/build.log" | head -40; exit 1; }
      wait
      for b in $BASES; do [ -x $b/build-gpu/bench/bench_cuda ] && echo "$b build: ok" || echo "$b build: FAILED"; done
      echo "build: ok" ;;
    test)
      timeout "${TEST_TIMEOUT:-120}" $T "${TEST_CASES:-[cuda]}" > "$OUT/test_cuda.log" 2>&1
      echo "test_cuda: exit $?"; grep -E "FAILED|REQUIRE|with expansion|^  [a-z]" "$OUT/test_cuda.log" | head -30
      tail -3 "$OUT/test_cuda.log"
      if [ -x $TB ]; then
        timeout 120 $TB > "$OUT/test_cuda_backend.log" 2>&1
        echo "test_cuda_backend: exit $?"; grep -E "FAILED|REQUIRE|with expansion" "$OUT/test_cuda_backend.log" | head -10
        tail -3 "$OUT/test_cuda_backend.log"
      fi ;;
    bench)
      for v in $(bench_versions); do
        name=$(bench_name $v)
        timeout "${BENCH_TIMEOUT:-240}" $v/bench/bench_cuda --benchmark_filter="${BENCH_FILTER:-Rumba|Cesium|LbvhBuild/1000000}" \
          --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > "$OUT/$name.txt" 2>&1
        echo "$name: exit $?"; grep -E "median|device|what|rror" "$OUT/$name.txt"
      done
      # Benchmarks for this tree alone (long ones that the bases need not repeat).
      if [ -n "${BENCH_TREE_FILTER:-}" ]; then
        timeout "${BENCH_TIMEOUT:-240}" build-gpu/bench/bench_cuda --benchmark_filter="$BENCH_TREE_FILTER" \
          --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > "$OUT/bench_cuda_tree.txt" 2>&1
        echo "bench_cuda_tree: exit $?"; grep -E "median|device|what|rror" "$OUT/bench_cuda_tree.txt"
      fi ;;
    scenes)
      for path in fused multi_kernel; do for solver in gauss_seidel jacobi; do
        timeout 90 $D --scene examples/scenes/rumba_dress.json --backend cuda --frame-path $path --solver $solver \
          --no-frames --out /tmp/out-$path > "$OUT/rumba_${path}_$solver.txt" 2>&1
        echo "== rumba_dress, $path, $solver: exit $?"
        grep -vE '^\[' "$OUT/rumba_${path}_$solver.txt" | grep -E "device|time|D-BVH|feature|S-BVH|iterations|inside|penetration|strain|gap|fastest|NaN|within|check"
      done; done ;;
    profile)
      frames=${PROFILE_FRAMES:-12}
      for solver in ${PROFILE_SOLVERS:-gauss_seidel jacobi}; do
        TRYON_CUDA_GRAPHS=0 timeout "${PROFILE_TIMEOUT:-120}" ncu --clock-control none --cache-control none \
          --metrics gpu__time_duration.sum \
          --csv --print-units base $D --scene examples/scenes/rumba_dress.json --backend cuda --frame-path multi_kernel \
          --solver $solver --frames $frames --no-frames --out /tmp/out-profile > "$OUT/ncu_$solver.csv" 2>&1
        echo "== ncu, rumba_dress, multi_kernel, $solver, $frames frames: exit $?"
        # Frame 0 is the start pose: frames - 1 frames are stepped.
        python3 scripts/ncu_table.py "$OUT/ncu_$solver.csv" $((frames - 1)) | tee "$OUT/ncu_$solver.txt" | head -30
      done
      # One frame of the 528-pair batch kernel: its time, DRAM traffic and
      # occupancy (is the batch bound by bandwidth or by latency?). Setting
      # up the batch and replaying its kernel for each metric pass took more
      # than 60 s with 1,056 pairs (run 5).
      timeout "${BATCH_PROFILE_TIMEOUT:-180}" ncu --clock-control none -k regex:fused_kernel --launch-skip 20 --launch-count 1 \
        --metrics gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum,dram__throughput.avg.pct_of_peak_sustained_elapsed,lts__t_sector_hit_rate.pct,sm__warps_active.avg.pct_of_peak_sustained_active,sm__throughput.avg.pct_of_peak_sustained_elapsed \
        build-gpu/bench/bench_cuda --benchmark_filter='BM_CesiumBatch/pairs:528/blocks_per_sm:2/jacobi:0' \
        --benchmark_min_time=0.01 > "$OUT/ncu_batch.txt" 2>&1
      echo "== ncu, batch kernel, 528 CesiumMan pairs: exit $?"
      grep -E "duration|bytes|throughput|hit_rate|warps_active" "$OUT/ncu_batch.txt" | head -12 ;;
    lbvh_profile)
      # ncu's time of each kernel of the first LBVH builds of 1M boxes, in
      # every version: which stage of the build takes the time.
      for v in $(bench_versions); do
        name=$(bench_name $v)
        timeout 120 ncu --clock-control none --metrics gpu__time_duration.sum --csv --print-units base --launch-count 40 \
          $v/bench/bench_cuda --benchmark_filter='BM_CudaLbvhBuild/1000000/' --benchmark_min_time=0.01 \
          > "$OUT/ncu_lbvh_$name.csv" 2>&1
        echo "== ncu, LBVH build of 1M, $name: exit $?"
        python3 scripts/ncu_table.py "$OUT/ncu_lbvh_$name.csv" 3 | head -16
      done ;;
    shared_kernels)
      # Kernels with static shared memory of their own (the fused batch
      # kernel's dynamic shared memory does not show here: it is named by its
      # kernel). cuobjdump's SHARED includes the block's reserved shared
      # memory (1 KB on sm_90, what a kernel with none shows), so the value
      # that most of the library's kernels show is taken as that reserve.
      lib=build-gpu/backends/cuda/libtryon_cuda.so
      cuobjdump -res-usage $lib 2>&1 | awk '/Function/ {name=$2} /SHARED:/ {for (i=1;i<=NF;i++) if ($i ~ /^SHARED:/) {split($i,a,":"); print a[2]+0, name}}' \
        | sort -u > "$OUT/kernels_shared.txt"
      reserve=$(awk '{print $1}' "$OUT/kernels_shared.txt" | sort -n | uniq -c | sort -rn | awk 'NR == 1 {print $2}')
      awk -v r="$reserve" '$1 > r' "$OUT/kernels_shared.txt" > "$OUT/shared_kernels.txt"
      echo "kernels of $lib: $(wc -l < "$OUT/kernels_shared.txt"); with shared memory beyond the ${reserve} B that every one shows: $(wc -l < "$OUT/shared_kernels.txt")"
      while read -r bytes name; do
        named=no; for k in ${RACECHECK_KERNELS:-}; do [[ $name == *"$k"* ]] && named=yes; done
        echo "  $bytes B, named: $named, $(echo "${name%:}" | c++filt | cut -c1-110)"
      done < "$OUT/shared_kernels.txt" ;;
    sanitize)
      for tool in ${SANITIZE_TOOLS:-memcheck racecheck}; do
        if [ $tool = memcheck ]; then cases=${MEMCHECK_CASES:-[fused],[batch]}; else
          cases=${RACECHECK_CASES:-[racecheck]}; fi
        graphs=1; [ $tool = racecheck ] && graphs=${RACECHECK_GRAPHS:-0}
        if [ "${SANITIZE_JOBS:-1}" -gt 1 ]; then
          # One process a test case, SANITIZE_JOBS at a time, a log each
          # (racecheck over the whole cuda set did not fit one process's time).
          rm -f "$OUT"/sanitizer-$tool-*  # a warm machine keeps the last call's logs
          $T "$cases" --list-test-names-only | grep -v '^$' | awk '{print NR " " $0}' > "$OUT/cases-$tool.txt"
          export -f sanitize_case; export T OUT RACECHECK_KERNELS
          [ $tool = racecheck ] && [ -n "${RACECHECK_KERNELS:-}" ] && echo "racecheck instruments only kernels named by: $RACECHECK_KERNELS"
          timeout "${SANITIZE_TIMEOUT:-150}" xargs -a "$OUT/cases-$tool.txt" -P "$SANITIZE_JOBS" -d '\n' -n 1 \
            bash -c "sanitize_case $tool $graphs \"\$1\"" _
          while read -r index name; do
            [ -f "$OUT/sanitizer-$tool-$index.rc" ] || echo "  $index did not finish (time limit): $name"
          done < "$OUT/cases-$tool.txt"
          echo "compute-sanitizer $tool: $(wc -l < "$OUT/cases-$tool.txt") test cases, one process each (above)"
        else
          TRYON_CUDA_GRAPHS=$graphs timeout "${SANITIZE_TIMEOUT:-150}" compute-sanitizer --tool $tool --error-exitcode 9 $T "$cases" \
            > "$OUT/sanitizer-$tool.log" 2>&1
          echo "compute-sanitizer $tool: exit $? ($(sanitizer_summary "$OUT/sanitizer-$tool.log"))"
        fi
        if [ -x $TB ]; then
          TRYON_CUDA_GRAPHS=1 timeout 120 compute-sanitizer --tool $tool --error-exitcode 9 $TB > "$OUT/sanitizer-$tool-backend.log" 2>&1
          echo "compute-sanitizer $tool, test_cuda_backend: exit $? ($(sanitizer_summary "$OUT/sanitizer-$tool-backend.log"))"
        fi
      done ;;
  esac
  echo "($step: $(( $(date +%s) - start )) s)"
  tar -czf "$RESULT/logs.tgz" -C "$OUT" .
done
