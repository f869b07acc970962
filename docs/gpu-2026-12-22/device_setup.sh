# Sourced by run34.sh, run35.sh and run36.sh on the device, from the repository root:
# links /work/main to this tree (the binaries name their data there),
# unpacks the GPU dependencies (.deps) and the Rumba scene, links the data
# and scenes into the other builds' folders, and makes $LOGS. Sets R, M, D
# (the dependencies' libraries), LOGS and start, and defines job (one
# process under a time limit, and its verdict in one line).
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
