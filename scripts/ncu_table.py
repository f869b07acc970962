#!/usr/bin/env python3
"""Sum an ncu CSV (gpu__time_duration.sum per kernel) by stage.

Usage: ncu_table.py FILE.csv FRAMES
FRAMES: the frames profiled, or the name of a stage launched once a frame
(FeaturePoints), whose launches count them.
A kernel's stage is the tryon functor it runs (for_each_kernel<tryon::X>,
for_each_lanes_kernel<G, tryon::X>), else the kernel's own name (CUB's
sorts and scans). Prints microseconds a frame and launches a frame,
largest first.
"""
import csv
import re
import sys
from collections import defaultdict


def stage_of(name):
    found = re.search(r"for_each(?:_offset|_lanes)?_kernel<(?:\d+,\s*)?(?:tryon::)?([A-Za-z_:]+)", name)
    if found:
        return found.group(1)
    return re.split(r"[<(]", name, maxsplit=1)[0].strip() or name


def main():
    path, frames_arg = sys.argv[1], sys.argv[2]
    with open(path, newline="") as f:
        lines = [line for line in f if line.startswith('"')]  # ncu's own messages are not CSV
    time_ns, launches = defaultdict(float), defaultdict(int)
    for row in csv.DictReader(lines):
        if row.get("Metric Name") != "gpu__time_duration.sum":
            continue
        stage = stage_of(row["Kernel Name"])
        time_ns[stage] += float(row["Metric Value"].replace(",", ""))
        launches[stage] += 1
    frames = int(frames_arg) if frames_arg.isdigit() else launches[frames_arg]
    if frames == 0:
        sys.exit(f"ncu_table: no launch of {frames_arg}")
    print(f"{frames} frames")
    total = sum(time_ns.values())
    print(f"{'stage':48s} {'us/frame':>9s} {'launches/frame':>15s}")
    for stage in sorted(time_ns, key=time_ns.get, reverse=True):
        print(f"{stage[:48]:48s} {time_ns[stage] / frames / 1e3:9.1f} {launches[stage] / frames:15.1f}")
    print(f"{'total (kernels alone, no gaps)':48s} {total / frames / 1e3:9.1f} {sum(launches.values()) / frames:15.1f}")


if __name__ == "__main__":
    main()
