#!/usr/bin/env bash
# Run 19's benchmarks: the shipped code's against f77e5aa's (those FILTER
# matches, default the batches), in turn, ROUNDS times (default 2), in one call, on benchmarks built off the device
# and carried in .prebuilt (bench_cuda, base/bench_cuda and base's
# libtryon_cuda.so). VARIANTS (default "head base") names the builds in
# their order; "new" is .prebuilt/new (bench_cuda and libtryon_cuda.so).
# The binaries name their data by the absolute paths of the machine that
# built them (/work/main/build/data, /work/main/examples);
# this script makes those paths here. Run from the repository root.
set -u
R=$(pwd -P) L=$(pwd -P)/.prebuilt M=/work/main
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "bench19: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
D=/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake || exit 1
# Builds made in the worktrees .base (f77e5aa) and .base_walk (the branch
# walk-reload) read their own build/data and examples (the same scene).
for w in .base .base_walk; do
  mkdir -p $M/$w/build
  [ -e $M/$w/build/data ] || ln -s $M/build/data $M/$w/build/data
  [ -e $M/$w/examples ] || ln -s $M/examples $M/$w/examples
done
OUTD=${OUT:-/tmp}/bench19; mkdir -p "$OUTD"
FILTER=${FILTER:-Batch}
for round in $(seq ${ROUNDS:-2}); do
  for v in ${VARIANTS:-head base}; do
    case $v in
      head) lib=$L bin=$L/bench_cuda ;;
      *) lib=$L/$v bin=$L/$v/bench_cuda ;;
    esac
    LD_LIBRARY_PATH=$lib:$D timeout ${BENCH_TIMEOUT:-120} $bin --benchmark_filter="$FILTER" \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true > "$OUTD/$v-$round.txt" 2>&1
    echo "$v round $round: exit $?"
    grep -E "median|device|rror" "$OUTD/$v-$round.txt"
  done
done
