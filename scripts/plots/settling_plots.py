#!/usr/bin/python3
"""How a DEM column collapse comes to rest (viscol collapse --model dem).

usage: settling_plots.py RUN_DIR [OUT_DIR=RUN_DIR]
Reads RUN_DIR/summary.json and RUN_DIR/surface.csv (every surface frame) and writes
OUT_DIR/settling.png, printing its path: (top) front x_f, final height H_inf and repose angle
against time, the angle by the rules of docs/collapse_metrics.md for every frame
(scripts/surface_metrics.py); (bottom) the fastest network grain against the rest speed, the
number of network grains faster than it, and the kinetic energy of the free grains. The flow ends
where the front stops; the deposit is at rest once no network grain is faster than the rest speed
for dem_collapse/rest_window (docs/dem_collapse.md, "Rest"). Exit code 3 without matplotlib.
"""
import csv
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from surface_metrics import frame_metrics  # noqa: E402

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # the caller reports this
    print(f"settling_plots: needs matplotlib ({e})", file=sys.stderr)
    sys.exit(3)


def surface_frames(path):
    """{time: ([x], [h])} from surface.csv (time_s,x_m,h_m; h above the datum)."""
    frames = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            x, h = frames.setdefault(float(row["time_s"]), ([], []))
            x.append(float(row["x_m"]))
            h.append(float(row["h_m"]))
    return frames


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = argv[1]
    out = argv[2] if len(argv) > 2 else run
    s = json.load(open(os.path.join(run, "summary.json")))
    r, p = s["results"], s["parameters"]
    d_mean = 0.5 * (p["material"]["d_min"] + p["material"]["d_max"])
    thr = p["metrics"]["front_threshold"] * d_mean
    t = r["metrics"]["front"]["time_s"]
    frames = surface_frames(os.path.join(run, "surface.csv"))
    ft = sorted(frames)
    m = [frame_metrics(*frames[k], thr) for k in ft]

    fig, (a, b, c) = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    a.plot(ft, [1e3 * v[0] for v in m], "C0", label="front $x_f$")
    a.plot(ft, [1e3 * v[1] for v in m], "C1", label="$H_\\infty$")
    a.set_ylabel("[mm]")
    a2 = a.twinx()
    flank = [(k, v[2]) for k, v in zip(ft, m) if v[2] > 0]  # no flank before the gate opens
    a2.plot([k for k, _ in flank], [v for _, v in flank], "C2", label="repose angle")
    a2.set_ylabel("repose angle [deg]", color="C2")
    lines = a.get_lines() + a2.get_lines()
    a.legend(lines, [ln.get_label() for ln in lines], fontsize=8, ncol=3, loc="lower center",
             bbox_to_anchor=(0.5, 1.0), frameon=False)
    final = r["metrics"]
    fig.suptitle(f'{r["n_particles"]} grains, kappa {r["kappa"]:.0f}: runout {1e3 * final["runout_m"]:.1f} mm, '
                f'angle {final["repose_angle_deg"]:.1f} deg, '
                f'{"at rest" if r["at_rest"] else "NOT at rest"} at {r["collapse_time_s"]:.2f} s', fontsize=9)

    n = len(t)
    b.semilogy(t[1:], r["max_network_speed_m_s"][1:n], "C0", label="fastest network grain")
    b.semilogy(t[1:], r["max_grain_speed_m_s"][1:n], "C0", lw=0.6, alpha=0.5,
               label="fastest grain")
    b.axhline(r["rest_speed_m_s"], color="k", ls=":", label="end-of-flow speed")
    strict = r.get("strict_rest_speed_m_s")
    if strict is not None and strict < r["rest_speed_m_s"]:
        b.axhline(strict, color="k", ls="--", lw=0.8, label="strict rest speed")
    eof = r.get("end_of_flow", {})
    if eof.get("reached") and eof.get("time_s", 0) < r["collapse_time_s"]:
        b.axvline(eof["time_s"], color="0.5", lw=0.8, label="end of flow")
    b.set_ylabel("speed [m/s]")
    b.legend(fontsize=8, loc="upper right")

    c.semilogy(t[1:], [max(v, 0.5) for v in r["n_network_moving"][1:n]], "C3")
    c.set_ylabel("network grains above\nthe rest speed", color="C3")
    c.set_xlabel("t [s]")
    ke = r["kinetic_energy_j"]
    if isinstance(ke, list) and ke:
        c2 = c.twinx()
        pos = [(a, v) for a, v in zip(t[1:], ke[1:n]) if v > 0]
        c2.semilogy([a for a, _ in pos], [v for _, v in pos], "C7", lw=0.8)
        c2.set_ylabel("kinetic energy [J]", color="C7")
    rev = s.get("viscol", {}).get("revision", "?")
    fig.text(0.01, 0.005, f"viscol {rev}", fontsize=6, color="0.4")
    fig.tight_layout()
    path = os.path.join(out, "settling.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
