#!/usr/bin/env bash
# Run 42 (not yet run; about 60 s): where a query round's time goes, by
# instruction. ncu's source counters (SASS) on two launches of the 7K
# skirt's query stages (Chain, 8 lanes) and one of its feature points,
# graphs off; prints each kernel's 40 instructions with the most warp
# stall samples, with their share. The next step of "The query stages'
# instructions" in docs/gpu-fast-path.md. Run from the repository root with
# .prebuilt/lineinfo (make_prebuilt38.sh, rebuilt at the commit to profile)
# and .deps carried.
set -u
N=$(pwd -P)/.prebuilt/lineinfo
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
source docs/gpu-2026-12-22/device_setup.sh
export LD_LIBRARY_PATH=$N:$D
profile() {  # profile NAME KERNEL-REGEX SKIP COUNT
  TRYON_CUDA_GRAPHS=0 timeout 100 $NCU --clock-control none --section SourceCounters --section WarpStateStats \
    --import-source yes --kernel-name-base demangled --kernel-name "regex:$2" --launch-skip $3 --launch-count $4 \
    -f -o $LOGS/$1 $N/bench_cuda --benchmark_filter='BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/' \
    --benchmark_min_time=0.05 > $LOGS/$1.run.log 2>&1
  echo "$1: exit $?"
  $NCU -i $LOGS/$1.ncu-rep --page source --csv --print-source sass > $LOGS/$1.sass.csv 2>&1
  python3 - $LOGS/$1.sass.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
head = [k for k, r in enumerate(rows) if "Source" in r]
if not head: print("no SASS page:", " ".join(" ".join(r) for r in rows[:3])[:300]); sys.exit()
h = rows[head[0]]
# The column of all the warp stall samples; ncu's names vary by version.
cols = [k for k, name in enumerate(h) if "Sampling" in name and "Not" not in name] or \
       [k for k, name in enumerate(h) if "Samples" in name]
if not cols: print("columns:", h); sys.exit()
c, src = cols[0], h.index("Source")
body = [r for r in rows[head[0] + 1:] if len(r) > max(c, src)]
def num(v):
    try: return float(v.replace(",", ""))
    except ValueError: return 0.0
total = sum(num(r[c]) for r in body) or 1.0
print("column:", h[c], "| samples:", int(total), "| instructions:", len(body))
for r in sorted(body, key=lambda r: -num(r[c]))[:40]:
    print("%5.1f%%  %s" % (100 * num(r[c]) / total, r[src][:110]))
PY
}
profile chain 'tryon::Chain<' 6 2
profile features 'FeaturePoints' 2 1
rm -f $LOGS/*.ncu-rep
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
