# Sourced by run60.sh to run64.sh after device_setup.sh, with LOGS set:
# save (the logs into $OUT/logs.tgz, after each step, so that a call cut
# short keeps the steps before) and bench LABEL LIBDIR FILTER LIMIT (one
# bench_cuda process, medians of 3, and its rows' device figures in one
# line each).
save() { tar czf $OUT/logs.tgz -C $LOGS .; }
bench() {
  LD_LIBRARY_PATH=$2:$D timeout $4 "$2/bench_cuda" --benchmark_filter="$3" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true > $LOGS/$1.txt 2>&1
  echo "$1: exit $? at $(( $(date +%s) - start )) s"
  grep -E '_median|rror' $LOGS/$1.txt | sed -E 's/iterations:20.manual_time_//; s/ +/ /g' |
    grep -oE '^[^ ]+|device_ms=[0-9.]+|device_pairs_per_s=[0-9.]+k?|device_mean_pairs_per_s=[0-9.]+k?|rror.*' | paste -sd' ' |
    sed -E 's/ (BM_)/\n\1/g'
  save
}
# batch_checks LIBDIR NAME CASE...: in the background, LIBDIR's whole
# test_cuda (log test_cuda-NAME) and memcheck on each batch-against-single-
# runs CASE, such as 'Gauss-Seidel\, 1' (Catch2 reads a comma in a name as
# "or": escaped). The caller waits.
batch_checks() {
  local dir=$1 name=$2 s; shift 2
  LD_LIBRARY_PATH=$dir:$D job test_cuda-$name 150 $dir/test_cuda &
  for s in "$@"; do
    LD_LIBRARY_PATH=$dir:$D job "memcheck-${s%%\\*}" 200 compute-sanitizer --tool memcheck --error-exitcode 9 \
      $dir/test_cuda "cuda: a batch equals single runs\, $s block*" &
  done
}
