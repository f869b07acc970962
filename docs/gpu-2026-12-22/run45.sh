#!/usr/bin/env bash
# Run 45, one call (about 150 s): where the fused batch kernel's time goes,
# by source line. ncu's source counters on main's library built with
# -lineinfo (.prebuilt/lineinfo, make_prebuilt43.sh's second build), graphs
# off, caches flushed, clocks left to the card:
#  - three consecutive launches of fused_kernel in the 528-walk CesiumMan
#    batch (Gauss-Seidel, 2 blocks a multiprocessor): whole frames, or the
#    halves of a rebuild frame;
#  - the 7K skirt's Jacobi gather (JacobiSubstep) and its frame's first
#    query stage (Chain, 8 lanes).
# Each report is printed as SASS, as CUDA source lines and as both
# (whichever this ncu writes), into $LOGS; the summary prints each
# kernel's time and its 30 source lines with the most stall samples.
# Then memcheck (graphs on) on two batch cases with main's build
# (.prebuilt/batch), whose rebuilds are batched since the sweep of run 38.
# Run from the repository root with .prebuilt/lineinfo, .prebuilt/batch and
# .deps carried.
set -u
N=$(pwd -P)/.prebuilt/lineinfo
NCU=${NCU:-/opt/nvidia/nsight-compute/2025.3.1/ncu}
source docs/gpu-2026-12-22/device_setup.sh
export LD_LIBRARY_PATH=$N:$D
profile() {  # profile NAME KERNEL-REGEX SKIP COUNT FILTER
  TRYON_CUDA_GRAPHS=0 timeout 150 $NCU --clock-control none --section SourceCounters --section WarpStateStats \
    --section SpeedOfLight --import-source yes --kernel-name-base demangled --kernel-name "regex:$2" \
    --launch-skip $3 --launch-count $4 -f -o $LOGS/$1 $N/bench_cuda --benchmark_filter="$5" \
    --benchmark_min_time=0.05 > $LOGS/$1.run.log 2>&1
  echo "$1: exit $? at $(( $(date +%s) - start )) s"
  for how in sass cuda cuda,sass; do
    $NCU -i $LOGS/$1.ncu-rep --page source --csv --print-source $how > $LOGS/$1.$how.csv 2> $LOGS/$1.$how.err
  done
  $NCU -i $LOGS/$1.ncu-rep --page details --csv > $LOGS/$1.details.csv 2>&1
  grep -E '"Duration"' $LOGS/$1.details.csv | cut -c1-200
  python3 - $LOGS/$1.cuda.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
head = [k for k, r in enumerate(rows) if any("Sampling (All" in c for c in r)]
if not head: print("no source page:", " | ".join(" ".join(r) for r in rows[:3])[:300]); sys.exit()
for hk, k in enumerate(head):
    h = rows[k]
    c = [i for i, n in enumerate(h) if "Sampling (All" in n][0]
    end = head[hk + 1] - 1 if hk + 1 < len(head) else len(rows)
    body = [r for r in rows[k + 1:end] if len(r) > c]
    num = lambda v: float(v.replace(",", "")) if v.replace(",", "").replace(".", "").isdigit() else 0.0
    total = sum(num(r[c]) for r in body) or 1.0
    print("section", hk, "| samples", int(total), "| rows", len(body), "| before:", " ".join(rows[k - 1])[:120])
    for r in sorted(body, key=lambda r: -num(r[c]))[:30]:
        print("%5.1f%%  %s" % (100 * num(r[c]) / total, " | ".join(x.strip() for x in r[:2])[:150]))
PY
}
profile batch 'fused_kernel' 30 3 'BM_CesiumBatch/pairs:528/blocks_per_sm:2/jacobi:0'
profile gather 'for_each_kernel<tryon::JacobiSubstep' 40 1 'BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
profile query 'tryon::Chain<tryon::PlaceAttachments' 6 1 'BM_RumbaFrame/garment:0/fused:0/jacobi:1/threads:0/'
rm -f $LOGS/*.ncu-rep
A=$(pwd -P)/.prebuilt/batch
MC=(compute-sanitizer --tool memcheck --error-exitcode 9)
( export LD_LIBRARY_PATH=$A:$D
  job mc-batch-gs2 200 "${MC[@]}" $A/test_cuda 'cuda: a batch equals single runs\, Gauss-Seidel\, 2 blocks a multiprocessor' &
  job mc-batch-skinned 200 "${MC[@]}" $A/test_cuda 'cuda: a batch of skinned bodies equals single runs' &
  wait )
echo "(all done at $(( $(date +%s) - start )) s)"
tar czf $OUT/logs.tgz -C $OUT logs && rm -r $LOGS
