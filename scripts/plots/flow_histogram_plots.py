#!/usr/bin/python3
"""Where a continuum collapse flowed in (I_c, I_v) (viscol collapse, depth-averaged or mu-i-2d).

usage: flow_histogram_plots.py RUN_DIR [POINTS_CSV]
Reads RUN_DIR/summary.json (results/rheology_range/joint_histogram, docs/closed_loop.md) and
writes RUN_DIR/flow_histogram.png, printing its path: the fraction of the flowing measure (volume
x time) per log bin of I_c and I_v, the dry row (I_v < 1e-7, I_v = 0 included) as a strip below,
the calibrated box of the rheology used and, with POINTS_CSV (a points.csv of viscol calibrate),
its shear-cell points. The measure beyond the plotted span (I < 1e-7 in I_c, I >= 1e2, I_c = 0)
is stated in the title. Exit code 3 without matplotlib or numpy.
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm
    import numpy as np
except ImportError as e:  # the caller reports this
    print(f"flow_histogram_plots: needs matplotlib and numpy ({e})", file=sys.stderr)
    sys.exit(3)

ZERO, UNDER = 0, 1  # the classes of docs/closed_loop.md; the log bins follow, overflow last


def read_points(path):
    """[(I_c, I_v)] of the table's rows with both numbers (unsteady rows too: they were run)."""
    pts = []
    with open(path) as f:
        rows = (line for line in f if not line.startswith("#"))
        for row in csv.DictReader(rows):
            try:
                ic, iv = float(row["I_c[1]"]), float(row["I_v[1]"])
            except (KeyError, ValueError):
                continue
            if math.isfinite(ic) and math.isfinite(iv) and ic > 0:
                pts.append((ic, iv))
    return pts


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = argv[1]
    points_csv = argv[2] if len(argv) > 2 else ""
    s = json.load(open(os.path.join(run, "summary.json")))
    rr = s["results"]["rheology_range"]
    h = rr["joint_histogram"]
    m = np.array(h["measure"], dtype=float)  # m[i, j]: I_c class i, I_v class j
    ec, ev = np.array(h["Ic_edges"]), np.array(h["Iv_edges"])
    n = len(ec) - 1
    total = m.sum()
    frac = m / total if total > 0 else m
    wet = frac[2:2 + n, 2:2 + n]                      # log bins in both
    dry = frac[2:2 + n, ZERO] + frac[2:2 + n, UNDER]  # I_v < first edge, per I_c log bin
    beyond = total and (frac.sum() - wet.sum() - dry.sum())

    fig = plt.figure(figsize=(7, 6.2))
    gs = fig.add_gridspec(2, 2, height_ratios=[12, 1], width_ratios=[30, 1], hspace=0.08,
                          wspace=0.05)
    ax = fig.add_subplot(gs[0, 0])
    axd = fig.add_subplot(gs[1, 0], sharex=ax)
    cax = fig.add_subplot(gs[:, 1])
    positive = frac[frac > 0]
    vmax = positive.max() if positive.size else 1.0
    norm = LogNorm(vmin=max(vmax * 1e-4, positive.min() if positive.size else 1e-4), vmax=vmax)
    wet_masked = np.ma.masked_where(wet <= 0, wet)
    mesh = ax.pcolormesh(ec, ev, wet_masked.T, norm=norm, cmap="viridis", shading="flat")
    axd.pcolormesh(ec, [0, 1], np.ma.masked_where(dry <= 0, dry)[None, :], norm=norm,
                   cmap="viridis", shading="flat")
    fig.colorbar(mesh, cax=cax, label="fraction of the flowing measure per bin")
    for a in (ax, axd):
        a.set_xscale("log")
    ax.set_yscale("log")
    axd.set_yticks([])
    axd.set_ylabel("dry", rotation=0, ha="right", va="center")
    ax.set_ylabel("$I_v$")
    axd.set_xlabel("$I_c$")
    plt.setp(ax.get_xticklabels(), visible=False)

    # Zoom to the occupied bins with a margin of one decade, inside the histogram's span.
    occ_c = np.nonzero(wet.sum(axis=1) + dry > 0)[0]
    occ_v = np.nonzero(wet.sum(axis=0) > 0)[0]
    xlo, xhi = (ec[occ_c[0]], ec[occ_c[-1] + 1]) if occ_c.size else (1e-3, 1)
    ylo, yhi = (ev[occ_v[0]], ev[occ_v[-1] + 1]) if occ_v.size else (1e-4, 1)

    v = rr["validity"]
    note = ""
    if rr.get("calibrated"):
        bx0, bx1 = v["Ic_min"], v["Ic_max"] if v["Ic_max"] is not None else ec[-1]
        by0, by1 = v["Iv_min"], v["Iv_max"] if v["Iv_max"] is not None else ev[-1]
        bx0 = max(bx0, ec[0])
        xlo, xhi = min(xlo, bx0), max(xhi, bx1)
        ylo, yhi = min(ylo, max(by0, ev[0])), max(yhi, by1)
    ax.set_xlim(max(ec[0], xlo / 10), min(ec[-1], xhi * 10))
    ax.set_ylim(max(ev[0], ylo / 10), min(ev[-1], yhi * 10))
    if rr.get("calibrated"):
        ytop = ax.get_ylim()[0] if by0 <= 0 else by0
        ax.plot([bx0, bx1, bx1, bx0, bx0], [ytop, ytop, by1, by1, ytop], "r-", lw=1.5,
                label="calibrated box", clip_on=True)
        if by0 <= 0:  # the box includes the dry row
            axd.plot([bx0, bx1], [0.5, 0.5], "r-", lw=3)
    else:
        note = "no calibrated box"

    if points_csv and os.path.exists(points_csv):
        pts = read_points(points_csv)
        wet_pts = [(c, w) for c, w in pts if w >= ev[0]]
        dry_pts = [c for c, w in pts if w < ev[0]]
        if wet_pts:
            ax.plot(*zip(*wet_pts), "o", mfc="w", mec="k", ms=6, label="shear-cell points")
        if dry_pts:
            axd.plot(dry_pts, [0.5] * len(dry_pts), "o", mfc="w", mec="k", ms=6)
        if not pts:
            note += ("; " if note else "") + "no points in " + os.path.basename(points_csv)
    else:
        note += ("; " if note else "") + "no shear-cell points (no points.csv beside the rheology)"
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper left")

    model = s["results"].get("model", "?")
    fo = rr.get("fraction_outside")
    title = f"{model}: flowing measure {total:.3g} {h['measure_unit']}"
    if fo is not None:
        title += f", {100 * fo:.1f} % outside the box"
    sub = f"dry row {100 * dry.sum():.1f} %; beyond the plotted span {100 * beyond:.2g} %"
    if note:
        sub += "; " + note
    ax.set_title(title + "\n" + sub, fontsize=9)
    path = os.path.join(run, "flow_histogram.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
