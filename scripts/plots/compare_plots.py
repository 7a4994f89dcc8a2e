#!/usr/bin/python3
"""Plots of a collapse comparison (viscol compare).

usage: compare_plots.py COMPARE_INPUTS_JSON OUT_DIR
Writes deposit_profiles.png, front.png and cost_vs_error.png into OUT_DIR and prints the path of
each file it wrote, one per line. Input: {label: summary.json of a collapse run}.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    runs = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    written = []

    fig, ax = plt.subplots(figsize=(7, 3.5))
    banded = False
    for label, s in runs.items():
        m = s["results"]["metrics"]
        p = m["final_profile"]
        line, = ax.plot([1e3 * x for x in p["x_m"]], [1e3 * h for h in p["h_m"]],
                        label=f'{label} ({s["parameters"]["collapse"]["model"]})')
        # The calibration band of compare.json (viscol compare adds it as compare_uncertainty):
        # the runout's as a shaded strip, H_inf's as a bar at the top of the deposit.
        u = s.get("compare_uncertainty", {})
        if "runout_m" in u:
            ax.axvspan(1e3 * u["runout_m"]["low"], 1e3 * u["runout_m"]["high"], color=line.get_color(),
                       alpha=0.25, lw=0)
            banded = True
        if "final_height_m" in u and p["h_m"]:
            top = max(range(len(p["h_m"])), key=lambda i: p["h_m"][i])
            lo, hi = u["final_height_m"]["low"], u["final_height_m"]["high"]
            ax.errorbar([1e3 * p["x_m"][top]], [1e3 * 0.5 * (lo + hi)], yerr=[[1e3 * 0.5 * (hi - lo)]],
                        color=line.get_color(), capsize=3, lw=1)
        col = s["parameters"]["column"]
    L0, H0 = 1e3 * col["length"], 1e3 * col["height"]
    ax.plot([0, L0, L0], [H0, H0, 0], "k:", lw=1, label="initial column")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("h [mm]")
    ax.set_title("Deposit profiles" + (" (shaded: 68 % calibration band of the runout)" if banded else ""))
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "deposit_profiles.png")
    fig.savefig(path, dpi=120)
    written.append(path)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    for label, s in runs.items():
        m = s["results"]["metrics"]
        ax.plot(m["front"]["time_s"], [1e3 * x for x in m["front"]["x_f_m"]], label=label)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("front x_f [mm]")
    ax.set_title("Front position")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "front.png")
    fig.savefig(path, dpi=120)
    written.append(path)
    plt.close(fig)

    labels = list(runs)
    ref = labels[0]
    for label, s in runs.items():
        if s["parameters"]["collapse"]["model"] == "dem":
            ref = label
            break
    ref_runout = runs[ref]["results"]["metrics"]["runout_m"]
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, s in runs.items():
        r = s["results"]
        wall = r.get("wall_time", r.get("solver", {}).get("wall_time_s",
                                                          r.get("solver", {}).get("wall_seconds", float("nan"))))
        err = abs(r["metrics"]["runout_m"] - ref_runout) / ref_runout
        ax.scatter([wall], [max(err, 1e-4)], label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(f"|runout - runout({ref})| / runout({ref})")
    ax.set_title("Cost against error")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "cost_vs_error.png")
    fig.savefig(path, dpi=120)
    written.append(path)
    plt.close(fig)
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
