#!/usr/bin/env python3
"""Runout, H_inf and repose angle of the surface frames (surface_NNNN.vtp, ASCII) of a collapse
output folder over time, by the rules of docs/collapse_metrics.md (front threshold, window
0.2-0.8 H_inf on the flank from the right-most maximum to the front). The summary.json of a run
has these for its last profile only (coupling/collapse/metrics.cc); this reads every frame, e.g.
the frame tables of docs/results/dem_collapse_history.md:

    python3 scripts/surface_metrics.py OUTPUT [front_threshold_m=1e-3] [every=1] [base_level_m=0]

base_level_m: the DEM collapse's `base_level_m` (summary.json), since its frames give h above
z = 0. Standard library only. `frame_metrics(x, h, threshold)` is imported by
scripts/plots/settling_plots.py."""
import sys, re, math


def frame_metrics(x, h, thr):
    """(runout x_f, H_inf, repose angle in degrees) of one profile h(x), h above the datum."""
    last = max((i for i in range(len(h)) if h[i] >= thr), default=None)
    if last is None:
        xf = x[0]
    elif last == len(h) - 1:
        xf = x[-1]
    else:
        xf = x[last] + (thr - h[last]) * (x[last + 1] - x[last]) / (h[last + 1] - h[last])
    H = max(h)
    imax = max(i for i in range(len(h)) if h[i] == H)
    sel = [(x[i], h[i]) for i in range(imax, (last or imax) + 1) if 0.2 * H <= h[i] <= 0.8 * H]
    ang = 0.0
    if len(sel) >= 2:
        n = len(sel); mx = sum(a for a, _ in sel) / n; my = sum(b for _, b in sel) / n
        b = sum((a - mx) * (c - my) for a, c in sel) / sum((a - mx) ** 2 for a, _ in sel)
        ang = math.degrees(math.atan(-b))
    return xf, H, ang


def main():
    thr = float(sys.argv[2]) if len(sys.argv) > 2 else 1e-3
    run = sys.argv[1]
    pvd = open(f'{run}/surface.pvd').read()
    frames = re.findall(r'timestep="([^"]+)" file="([^"]+)"', pvd)
    step = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    base = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    for k, (t, f) in enumerate(frames):
        if k % step and k != len(frames) - 1:
            continue
        txt = open(f'{run}/{f}').read()
        block = re.search(r'Name="position"[^>]*>(.*?)</DataArray>', txt, re.S).group(1).split()
        v = list(map(float, block))
        x = v[0::3]; h = [max(z - base, 0.0) for z in v[2::3]]
        xf, H, ang = frame_metrics(x, h, thr)
        print(f'{float(t):.3f} s  runout {xf*1e3:6.2f} mm  H_inf {H*1e3:6.2f} mm  angle {ang:5.2f} deg')


if __name__ == "__main__":
    main()
