#!/usr/bin/env python3
"""Summarizes a soak run's metrics CSV (tryon-drape --metrics-csv): NaN, the
worst strain and penetration, memory after the first frame, and the time per
frame at the start and the end of the run. Exits 1 on NaN, on memory that
grows after frame 1, or on a slowdown of more than 20 %: the median frame time
of the last loop of the body's motion against the first (the period, in frames,
is the second argument: 240 for the Rumba played back and forth; a third
argument moves the first period to start at that frame, for a run whose
start shared the machine)."""
import csv
import statistics
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
if len(rows) < 20:
    sys.exit(f"{sys.argv[1]}: need at least 20 frames, got {len(rows)}")
f = lambda r, k: float(r[k])
n = len(rows)
period = int(sys.argv[2]) if len(sys.argv) > 2 else 240
if n < 2 * period:
    period = n // 2  # a short run: first half against second half
finite = all(r["finite"] == "1" for r in rows)
rss = [f(r, "rss_mb") for r in rows]
dev = [f(r, "device_mb") for r in rows]
start = int(sys.argv[3]) if len(sys.argv) > 3 else 0
first, last = rows[start:start + period], rows[n - period:]
early = statistics.median(f(r, "total_ms") for r in first)
late = statistics.median(f(r, "total_ms") for r in last)
early_wall = statistics.median(f(r, "wall_ms") for r in first)
late_wall = statistics.median(f(r, "wall_ms") for r in last)
rss_growth = max(rss[1:]) - rss[0]
dev_growth = max(dev[1:]) - dev[0]
print(f"frames                         {n}")
print(f"NaN/Inf                        {'none' if finite else 'FOUND'}")
print(f"max strain over the run (%)    {100 * max(f(r, 'max_strain') for r in rows):.2f}")
print(f"worst mean strain (%)          {100 * max(f(r, 'mean_strain') for r in rows):.3f}")
print(f"worst p99 strain (%)           {100 * max(f(r, 'strain_p99') for r in rows):.3f}")
print(f"max penetration (mm)           {1e3 * max(f(r, 'max_depth_m') for r in rows):.3f}")
print(f"worst vertices inside          {max(int(r['inside']) for r in rows)}")
print(f"frames with any vertex inside  {sum(1 for r in rows if int(r['inside']) > 0)}")
fastest = max(f(r, 'max_speed_m_s') for r in rows)
print(f"fastest vertex (m/s)           {fastest:.2f}  (frames over 50 m/s: {sum(1 for r in rows if f(r, 'max_speed_m_s') > 50)})")
print(f"max stitch gap (mm)            {1e3 * max(f(r, 'max_seam_gap_m') for r in rows):.2f}")
print(f"RSS MB: frame 1 / max after it / last      {rss[0]:.1f} / {max(rss[1:]):.1f} / {rss[-1]:.1f}")
print(f"device MB: frame 1 / max after it / last   {dev[0]:.2f} / {max(dev[1:]):.2f} / {dev[-1]:.2f}")
print(f"frame ms (backend events), medians of frames {start + 1}-{start + period} / the last {period}  {early:.3f} / {late:.3f}  (ratio {late / early:.3f})")
print(f"frame ms (wall, step + stats), same                          {early_wall:.3f} / {late_wall:.3f}  (ratio {late_wall / early_wall:.3f})")
bad = []
if not finite:
    bad.append("NaN/Inf")
if rss_growth > 1.0:
    bad.append(f"RSS grew by {rss_growth:.1f} MB after frame 1")
if dev_growth > 0.0:
    bad.append(f"device memory grew by {dev_growth:.2f} MB after frame 1")
if late > 1.2 * early:
    bad.append(f"slowdown: {late / early:.2f}x")
print("soak: " + ("passed" if not bad else "FAILED: " + "; ".join(bad)))
sys.exit(1 if bad else 0)
