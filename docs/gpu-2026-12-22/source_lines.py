#!/usr/bin/env python3
# Ranks the source lines of an ncu report by warp stall samples:
#   ncu -i R.ncu-rep --page source --csv --print-source cuda,sass > R.csv
#   python3 source_lines.py R.csv [TOP]
# prints, for each kernel launch in the report, its TOP lines (default 30)
# with their share of the launch's samples (run45.sh's reports).
import csv, sys, collections
path = sys.argv[1]; top = int(sys.argv[2]) if len(sys.argv) > 2 else 30
rows = csv.reader(open(path))
file = None; hdr = None; report = 0; seen_files = set()
agg = collections.defaultdict(lambda: collections.Counter())
src = {}
totals = collections.Counter()
for r in rows:
    if not r: continue
    if r[0] == "File Path":
        f = r[1]
        if (report, f) in seen_files: report += 1
        seen_files.add((report, f)); file = f; continue
    if r[0] == "Function Name": continue
    if r[0] == "Line No": hdr = r; continue
    if hdr is None or r[0] == "": continue
    d = dict(zip(hdr[4:], r[4:])) if False else None
    try: s = float(r[4].replace(",", ""))
    except ValueError: s = 0.0
    key = (file.split('/work/main/')[-1].split('/usr/local/cuda/')[-1], int(r[0]))
    agg[report][key] += s
    src[key] = r[1].strip()
    totals[report] += s
for rep in sorted(agg):
    t = totals[rep] or 1
    print("report", rep, "samples", int(t))
    for (k, v) in agg[rep].most_common(top):
        print("%5.1f%%  %s:%d  %s" % (100 * v / t, k[0], k[1], src[k][:90]))
