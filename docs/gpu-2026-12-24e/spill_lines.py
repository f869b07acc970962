#!/usr/bin/env python3
"""Counts a kernel's local-memory loads and stores (LDL, STL: the spills
and the stack) by the source line that nvdisasm -g or -gi names for them.
  spill_lines.py SASS_FILE [TOP]
SASS_FILE: nvdisasm output of one cubin, with line information. Prints, for
each kernel whose name contains fused_kernel, the TOP lines (default 25)
with the most LDL and STL instructions."""
import collections
import re
import subprocess
import sys

path = sys.argv[1]
top = int(sys.argv[2]) if len(sys.argv) > 2 else 25
kernels = collections.OrderedDict()
kernel, where = None, "?"
for line in open(path, errors="replace"):
    m = re.match(r"\s*\.text\.(\S+):", line) or re.match(r"\s*\.section\s+\.text\.([^,\s]+)", line)
    if m:
        kernel, where = m.group(1), "?"
        continue
    m = re.search(r'//## File "([^"]+)", line (\d+)(.*)', line)
    if m:
        inl = re.findall(r'inlined at "([^"]+)", line (\d+)', m.group(3))
        chain = [(m.group(1), m.group(2))] + inl
        where = " < ".join("%s:%s" % (f.split("/")[-1], n) for f, n in chain[:3])
        continue
    m = re.search(r"\b(LDL|STL)(\.\S+)?\s", line)
    if m and kernel and "fused_kernel" in kernel:
        counts = kernels.setdefault(kernel, collections.Counter())
        counts[(m.group(1), where)] += 1
if not kernels:
    sys.exit("spill_lines: no LDL or STL in a fused_kernel in " + path)
names = subprocess.run(["c++filt"], input="\n".join(kernels), capture_output=True, text=True).stdout.split("\n")
for (mangled, counts), name in zip(kernels.items(), names):
    ld = sum(v for (op, _), v in counts.items() if op == "LDL")
    st = sum(v for (op, _), v in counts.items() if op == "STL")
    print("\n%s\n  %d LDL, %d STL instructions" % (name, ld, st))
    by_line = collections.Counter()
    for (op, where), v in counts.items():
        by_line[where] += v
    for where, v in by_line.most_common(top):
        print("  %4d  (LDL %d, STL %d)  %s" % (v, counts[("LDL", where)], counts[("STL", where)], where))
