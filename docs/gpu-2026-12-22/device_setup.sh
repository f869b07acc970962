# Sourced by run34.sh, run35.sh and run36.sh on the device, from the repository root:
# links /work/main to this tree (the binaries name their data there),
# unpacks the GPU dependencies (.deps) and the Rumba scene, links the data
# and scenes into the other builds' folders, and makes $LOGS. Sets R, M, D
# (the dependencies' libraries), LOGS and start, and defines job (one
# process under a time limit, and its verdict in one line) and chunk_checks
# (the tests and sanitizers of the branch refit-chunks).
R=$(pwd -P) M=/work/main
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "$M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
# The builds of make_prebuilt34.sh (in the worktree .branch) and of the
# session of 2026-12-22 (build-nolb, build-lineinfo) name their data and
# scenes under their own folders: the same files.
for d in build-nolb build-lineinfo .branch/build .branch/build-nolb .branch/build-lineinfo; do
  mkdir -p $M/$d && ln -sfn $M/build/data $M/$d/data
done
ln -sfn $M/examples $M/.branch/examples
LOGS=$OUT/logs; mkdir -p $LOGS
# job LOG SECONDS COMMAND...: runs one process into $LOGS/LOG.log and prints
# its exit status, seconds and the test or sanitizer summary lines.
job() {
  local log=$1 limit=$2; shift 2
  local s=$(date +%s)
  timeout $limit "$@" > $LOGS/$log.log 2>&1
  local rc=$?
  echo "$log|exit $rc|$(( $(date +%s) - s )) s|$(grep -E 'SUMMARY|^All tests passed|^test cases:|FAILED|No test' $LOGS/$log.log | sed 's/^=* *//' | tr '\n' ' ')"
}
# chunk_checks DIR: together, DIR's whole test_cuda and test_cuda_backend,
# memcheck on the refit, lanes, brute-force and CPU-agreement cases, and
# racecheck on the refit kernel in chunks over the refit and brute-force
# cases (graphs off, for racecheck).
chunk_checks() {
  local dir=$1
  export LD_LIBRARY_PATH=$dir:$D
  local MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
  local RC=(compute-sanitizer --tool racecheck --error-exitcode 9 --kernel-name kns=for_each_chunks)
  # Catch2 reads a comma in a name as "or": escaped.
  local TOPOLOGY='cuda: same Morton keys\, topology and boxes as the CPU backend'
  local NEAREST='cuda: queries equal brute force exactly\, after build and refit'
  job test_cuda 170 $dir/test_cuda &
  job test_cuda_backend 100 $dir/test_cuda_backend &
  job mc-topology 150 "${MC[@]}" $dir/test_cuda "$TOPOLOGY" &
  job mc-lanes 150 "${MC[@]}" $dir/test_cuda 'cuda: results do not depend on the threads a query' &
  job mc-nearest 150 "${MC[@]}" $dir/test_cuda "$NEAREST" &
  job mc-cpu 150 "${MC[@]}" $dir/test_cuda 'cuda: the GPU agrees with the CPU backend' &
  job rc-topology 150 env TRYON_CUDA_GRAPHS=0 "${RC[@]}" $dir/test_cuda "$TOPOLOGY" &
  job rc-nearest 150 env TRYON_CUDA_GRAPHS=0 "${RC[@]}" $dir/test_cuda "$NEAREST" &
  wait
}
