#!/usr/bin/env bash
# Run 35, one call (about 120 s): what stalls the 7K skirt's Jacobi stages.
# ncu --set full (with source counters; .prebuilt/lineinfo is this tree's
# bench_cuda and library built with -lineinfo) on a few launches of each
# kind of kernel of BM_RumbaFrame's Jacobi frame, graphs off: the gather
# (JacobiSubstep), the constraint pass, the query stages (Chain), the
# feature points and the refit in chunks. Prints each kernel's duration,
# warp-state (stall) breakdown and source hot spots; the reports are in
# $OUT/logs. Clocks are left to the card (--clock-control none, as in
# run 32). Run from the repository root with .prebuilt/lineinfo and .deps
# carried.
set -u
N=$(pwd -P)/.prebuilt/lineinfo
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
source docs/gpu-2026-12-22/device_setup.sh
export LD_LIBRARY_PATH=$N:$D
profile() {  # profile NAME KERNEL-REGEX SKIP COUNT
  TRYON_CUDA_GRAPHS=0 timeout 100 $NCU --clock-control none --set full --import-source yes --kernel-name-base demangled \
    --kernel-name "regex:$2" --launch-skip $3 --launch-count $4 -f -o $LOGS/$1 \
    $N/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/' \
    --benchmark_min_time=0.05 > $LOGS/$1.run.log 2>&1
  echo "$1: exit $?"
  $NCU -i $LOGS/$1.ncu-rep --page details --csv > $LOGS/$1.details.csv 2>&1
  python3 - $LOGS/$1.details.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
# ncu may print notes before the header: it is the first row naming the metrics.
head = [k for k, r in enumerate(rows) if "Metric Name" in r]
if not head: print("no details:", " ".join(" ".join(r) for r in rows[:3])[:300]); sys.exit()
h = rows[head[0]]; rows = rows[head[0]:]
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
    $(printf "smsp__pcsamp_warps_issue_stalled_%s," long_scoreboard short_scoreboard wait barrier membar lg_throttle mio_throttle math_pipe_throttle tex_throttle branch_resolving dispatch_stall no_instructions not_selected selected drain misc sleeping)smsp__pcsamp_sample_count \
    > $LOGS/$1.stalls.csv 2>&1
  python3 - $LOGS/$1.stalls.csv <<'PY'
import csv, sys
rows = [r for r in csv.reader(open(sys.argv[1])) if len(r) > 11]
if len(rows) < 3: print("no stall samples"); sys.exit()
h = rows[0]
for r in rows[2:]:  # rows[1] holds the units
    m = {h[k].replace("smsp__pcsamp_", "").replace("warps_issue_stalled_", ""): r[k].replace(",", "") for k in range(11, len(h))}
    n = float(m.pop("sample_count")) or 1.0
    print(r[0], r[4][:70], "| samples", int(n), "|", ", ".join("%s %.0f%%" % (k, 100 * float(v) / n) for k, v in m.items()))
PY
  $NCU -i $LOGS/$1.ncu-rep --page source --csv --print-source cuda > $LOGS/$1.source.csv 2>&1
  echo "source page: $(wc -l < $LOGS/$1.source.csv) lines"
}
profile gather 'kernel<tryon::JacobiSubstep' 40 2
profile constraints 'kernel<tryon::JacobiConstraintSteps' 40 1
profile chain 'tryon::Chain<' 6 2
profile features 'FeaturePoints' 2 1
profile refit 'for_each_chunks' 4 2
echo "(all done at $(( $(date +%s) - start )) s)"
# The reports themselves (.ncu-rep) were over the 16 MiB a file that comes
# back (run 38): they stay behind unless KEEP_REPORTS=1.
[ "${KEEP_REPORTS:-0}" = 1 ] || rm -f $LOGS/*.ncu-rep
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
