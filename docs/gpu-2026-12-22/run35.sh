#!/usr/bin/env bash
# Run 35, one call (about 120 s): what stalls the 7K skirt's Jacobi stages.
# ncu --set full (with source counters; .prebuilt/lineinfo is this tree's
# bench_cuda and library built with -lineinfo) on a few launches of each
# kind of kernel of BM_RumbaFrame's Jacobi frame, graphs off: the gather
# (JacobiSubstep), the constraint pass, the query stages (Chain), the
# feature points and the refit in chunks. Prints each kernel's duration,
# warp-state (stall) breakdown and source hot spots; the reports are in
# $OUT/logs. Run from the repository root with .prebuilt/lineinfo and .deps
# carried.
set -u
R=$(pwd -P) N=$(pwd -P)/.prebuilt/lineinfo M=/work/main
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
start=$(date +%s)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
[ -e $M ] || { mkdir -p /work && ln -s "$R" $M; }
[ "$(cd $M && pwd -P)" = "$R" ] || { echo "run35: $M is not this tree"; exit 1; }
mkdir -p /tmp/deps; for f in .deps/*.deb; do dpkg -x "$f" /tmp/deps; done
export LD_LIBRARY_PATH=$N:/tmp/deps/usr/lib/x86_64-linux-gnu
[ -f $M/build/data/rumba/shell0.obj ] || cmake -DSRC=$M/data/cipc -DDEST=$M/build/data -P $M/cmake/unpack_scene.cmake > /dev/null || exit 1
# The builds of make_prebuilt34.sh (in the worktree .branch) and of the
# session of 2026-12-22 (build-nolb, build-lineinfo) name their data and
# scenes under their own folders: the same files.
for d in build-nolb build-lineinfo .branch/build .branch/build-nolb .branch/build-lineinfo; do
  mkdir -p $M/$d && ln -sfn $M/build/data $M/$d/data
done
ln -sfn $M/examples $M/.branch/examples
LOGS=$OUT/logs; mkdir -p $LOGS
profile() {  # profile NAME KERNEL-REGEX SKIP COUNT
  TRYON_CUDA_GRAPHS=0 timeout 100 $NCU --set full --import-source yes --kernel-name-base demangled \
    --kernel-name "regex:$2" --launch-skip $3 --launch-count $4 -f -o $LOGS/$1 \
    $N/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/' \
    --benchmark_min_time=0.05 > $LOGS/$1.run.log 2>&1
  echo "$1: exit $?"
  $NCU -i $LOGS/$1.ncu-rep --page details --csv > $LOGS/$1.details.csv 2>&1
  python3 - $LOGS/$1.details.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
if not rows: sys.exit()
h = rows[0]
ix = {k: h.index(k) for k in ("ID", "Kernel Name", "Section Name", "Metric Name", "Metric Value") if k in h}
want = ("Duration", "Registers Per Thread", "Achieved Occupancy", "Warp Cycles Per Issued Instruction",
        "Stall Long Scoreboard", "Local Memory Spilling Requests", "L1/TEX Hit Rate", "L2 Hit Rate")
for r in rows[1:]:
    if len(r) < len(h): continue
    name = r[ix["Metric Name"]]
    if any(name.startswith(w) for w in want):
        print(r[ix["ID"]], r[ix["Kernel Name"]][:60], "|", name, "=", r[ix["Metric Value"]])
PY
  $NCU -i $LOGS/$1.ncu-rep --page raw --csv --metrics \
    smsp__pcsamp_warps_issue_stalled_long_scoreboard,smsp__pcsamp_warps_issue_stalled_short_scoreboard,smsp__pcsamp_warps_issue_stalled_wait,smsp__pcsamp_warps_issue_stalled_barrier,smsp__pcsamp_warps_issue_stalled_membar,smsp__pcsamp_warps_issue_stalled_lg_throttle,smsp__pcsamp_warps_issue_stalled_no_instructions,smsp__pcsamp_warps_issue_stalled_selected,smsp__pcsamp_sample_count \
    > $LOGS/$1.stalls.csv 2>&1
  cut -c1-400 $LOGS/$1.stalls.csv | tail -n +1 | head -8
  $NCU -i $LOGS/$1.ncu-rep --page source --csv --print-source cuda > $LOGS/$1.source.csv 2>&1
  echo "source page: $(wc -l < $LOGS/$1.source.csv) lines"
}
profile gather 'kernel<tryon::JacobiSubstep' 40 2
profile constraints 'kernel<tryon::JacobiConstraintSteps' 40 1
profile chain 'tryon::Chain<' 6 2
profile features 'FeaturePoints' 2 1
profile refit 'for_each_chunks' 4 2
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
