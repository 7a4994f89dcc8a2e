#!/usr/bin/env python3
"""Ablation table of lubrication-model choices at one wet shear-cell point against the paper's laws.

Usage: paper_ablation_table.py RUNS_DIR PREFIX [VARIANT ...]
Reads RUNS_DIR/PREFIX_VARIANT_kSEED/summary.json (viscol shear-cell output), groups the packings
of each variant and prints a Markdown table: measured I_c, I_v (bulk fit), mu_eff, phi_s, Z_c,
tau_v/tau, tau_v/(eta_f gamma_dot), mu_eff - mu_inert, and the paper's Eq. 3.1a, 3.1b, 3.2 at
the measured I_c, I_v, and Table 1's viscous (Boyer) mu at the measured I_v (Man et al., its
fitted coefficients).
Each cell is the mean over packings +- its standard error (sd / sqrt(n)); with one packing the
run's own standard error.
"""
import json
import math
import os
import re
import sys

# The paper's coefficients (its Fig. 4 caption, Eqs. 3.1a,b and 3.2).
MU_1C, MU_2C, I_C0 = 0.265, 0.625, 0.35
MU_3V, I_V0 = 1.1, 0.05
PHI_M, BETA_C, BETA_V = 0.605, 0.25, 0.78


def mu_inert(ic):
    return MU_1C + (MU_2C - MU_1C) / (1 + I_C0 / ic)


def fluid31a(iv):
    return MU_3V / (1 + I_V0 / iv) if iv > 0 else 0.0


def eq31a(ic, iv):
    return mu_inert(ic) + fluid31a(iv)


def eq31b(ic, iv):
    return mu_inert(ic) + iv + 2.5 * PHI_M * math.sqrt(iv)


def boyer_mu(iv):
    # Table 1's viscous row (paper Fig. 4c): mu_1v + dmu_c / (1 + I_v0 / I_v) + I_v + 5/2 phi_m sqrt(I_v)
    return 0.265 + 0.36 / (1 + 0.035 / iv) + iv + 2.5 * PHI_M * math.sqrt(iv) if iv > 0 else 0.265


def eq32(ic, iv):
    return PHI_M / ((1 + BETA_C * ic) * (1 + BETA_V * max(iv, 0.0) ** (0.5 + ic)))


def load(path):
    with open(path) as f:
        d = json.load(f)
    r = d["results"]
    m = r["measured"]
    v = {k: m[k]["value"] for k in ("I_c", "I_v", "mu_eff", "phi_s", "Z_c", "tau", "tau_v",
                                    "shear_rate", "phi_NR")}
    e = {k: m[k]["error"] for k in ("mu_eff", "phi_s")}
    v["eta_f"] = r["controls"]["eta_f"]
    v["steady"] = r["run"]["steady"]
    v["wall_time"] = r["run"]["wall_time"]
    v["nominal_rate"] = m.get("nominal_shear_rate", float("nan"))
    v["revision"] = d.get("viscol", {}).get("revision", "unknown")
    return v, e


def mean_se(xs, own_se=None):
    n = len(xs)
    mu = sum(xs) / n
    if n == 1:
        return mu, own_se[0] if own_se else float("nan")
    sd = math.sqrt(sum((x - mu) ** 2 for x in xs) / (n - 1))
    return mu, sd / math.sqrt(n)


def main():
    runs, prefix = sys.argv[1], sys.argv[2]
    pat = re.compile(re.escape(prefix) + r"_(.+)_k(\d+)$")
    groups = {}
    for name in sorted(os.listdir(runs)):
        mt = pat.match(name)
        if not mt or not os.path.exists(os.path.join(runs, name, "summary.json")):
            continue
        groups.setdefault(mt.group(1), []).append(load(os.path.join(runs, name, "summary.json")))
    order = sys.argv[3:] or sorted(groups)
    revisions = sorted({v["revision"] for g in groups.values() for v, _ in g})
    print(f"Binary revision(s): {', '.join(revisions)}.\n")
    print("| variant | n | I_c | I_v | mu_eff | Eq. 3.1a | Eq. 3.1b | Boyer (Fig. 4c) | mu - mu_inert | Eq. 3.1a fluid part "
          "| phi_s | Eq. 3.2 | Z_c | phi_NR | tau_v/tau | tau_v/(eta_f gdot) | U_w/h / gdot | wall s |")
    print("|" + "---|" * 18)
    for k in order:
        if k not in groups:
            continue
        g = groups[k]
        col = lambda key: [v[key] for v, _ in g]
        ic, _ = mean_se(col("I_c"))
        iv, _ = mean_se(col("I_v"))
        mu, mu_e = mean_se(col("mu_eff"), [e["mu_eff"] for _, e in g])
        phi, phi_e = mean_se(col("phi_s"), [e["phi_s"] for _, e in g])
        z, _ = mean_se(col("Z_c"))
        nr, _ = mean_se(col("phi_NR"))
        tvt, _ = mean_se([v["tau_v"] / v["tau"] for v, _ in g])
        tvn, _ = mean_se([v["tau_v"] / (v["eta_f"] * v["shear_rate"]) if v["eta_f"] > 0
                          else float("nan") for v, _ in g])
        nom, _ = mean_se([v["nominal_rate"] / v["shear_rate"] for v, _ in g])
        fl, fl_e = mean_se([v["mu_eff"] - mu_inert(v["I_c"]) for v, _ in g],
                           [e["mu_eff"] for _, e in g])
        wall = sum(col("wall_time")) / len(g)
        unsteady = sum(1 for v, _ in g if not v["steady"])
        print(f"| {k}{' (' + str(unsteady) + ' unsteady)' if unsteady else ''} | {len(g)} | {ic:.4f} | {iv:.4f} "
              f"| {mu:.3f} +- {mu_e:.3f} | {eq31a(ic, iv):.3f} | {eq31b(ic, iv):.3f} | {boyer_mu(iv):.3f} "
              f"| {fl:.3f} +- {fl_e:.3f} | {fluid31a(iv):.3f} "
              f"| {phi:.4f} +- {phi_e:.4f} | {eq32(ic, iv):.4f} | {z:.2f} | {nr:.3f} | {tvt:.3f} | {tvn:.1f} "
              f"| {nom:.3f} | {wall:.0f} |")


if __name__ == "__main__":
    main()
