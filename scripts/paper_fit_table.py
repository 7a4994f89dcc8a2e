#!/usr/bin/env python3
"""Tabulate a calibration against the paper's published coefficients (markdown on stdout).

    scripts/paper_fit_table.py CALIBRATION_DIR [--title TITLE]

CALIBRATION_DIR is the output folder of `viscol calibrate` (fit_report.json, points.csv,
summary.json). Writes: every fitted law of Table 1 and Eqs. 3.1a, 3.1b, 3.2, 3.5 with each
parameter as fitted +- its standard error beside the paper's value and their distance in standard
errors; then every point with the paper's Eq. 3.1a and Eq. 3.2 (at the paper's coefficients)
evaluated at the point's measured I_c, I_v.
"""
import argparse
import csv
import json
import math
import os
import sys

# The paper's Eq. 3.1a (mu_1c, mu_2c, I_c0, mu_3v, I_v0) and Eq. 3.2 (phi_m, beta_c, beta_v).
PAPER_31A = (0.265, 0.625, 0.35, 1.1, 0.05)
PAPER_32 = (0.605, 0.25, 0.78)

LAW_TITLES = {
    "jop_mu": "Table 1 row 1, mu(I_c) (Jop), dry points",
    "jop_phi": "Table 1 row 1, phi(I_c), dry points",
    "boyer_mu": "Table 1 row 2, mu(I_v) (Boyer), I_c <= 0.01",
    "boyer_phi": "Table 1 row 2, phi(I_v), I_c <= 0.01",
    "trulsson_mu": "Table 1 row 3, mu(I_s) (Trulsson)",
    "trulsson_phi": "Table 1 row 3, phi(I_s)",
    "tapia_mu": "Table 1 row 4, mu (Tapia)",
    "tapia_phi": "Table 1 row 4, phi (Tapia)",
    "ge_mu": "Table 1 row 5, mu(G) (Ge)",
    "ge_phi": "Table 1 row 5, phi(G)",
    "eq3_1a_mu": "Eq. 3.1a, mu_eff(I_c, I_v)",
    "eq3_1b_mu": "Eq. 3.1b, mu_eff(I_c, I_v)",
    "eq3_2_phi": "Eq. 3.2, phi_s(I_c, I_v)",
    "eq3_5_fc": "Eq. 3.5a, tau_c / sigma = f_c (alpha I_c^2 + I_v)",
    "eq3_5_fv": "Eq. 3.5a, tau_v / (eta_f gamma_dot) = f_v",
    "eq3_5_mu": "Eq. 3.5b, mu_eff = f_c alpha I_c^2 + (f_c + f_v) I_v",
}


def eq31a(Ic, Iv, p=PAPER_31A):
    m1, m2, Ic0, m3, Iv0 = p
    inert = m1 + (m2 - m1) / (1 + Ic0 / Ic) if Ic > 0 else m1
    return inert + (m3 / (1 + Iv0 / Iv) if Iv > 0 else 0.0)


def eq32(Ic, Iv, p=PAPER_32):
    phim, bc, bv = p
    return phim / ((1 + bc * Ic) * (1 + bv * Iv ** (0.5 + Ic))) if Iv > 0 else phim / (1 + bc * Ic)


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    a = abs(v)
    if a != 0 and (a < 1e-3 or a >= 1e4):
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}" if a < 1 else f"{v:.{digits}g}"


def law_rows(name, law):
    """Rows of the combined table for one law: its name, points and RMSE on the first row."""
    status = law.get("status", "?")
    head = f"`{name}` ({LAW_TITLES.get(name, law.get('law', name))})"
    info = f"{law.get('n_points', 0)}"
    rmse = fmt(law.get("rmse")) if status == "ok" else status
    ip = law.get("inertial_part")
    if status == "ok" and isinstance(ip, dict) and ip.get("from"):
        rmse += f"; inertial part: {ip['from']}"
    rows = []
    for k, (p, q) in enumerate(law.get("parameters", {}).items()):
        v, se, fixed, paper = q.get("value"), q.get("se"), q.get("fixed"), q.get("paper_value")
        if status != "ok":
            fitted, z = "-", "-"
        elif fixed:
            fitted, z = f"{fmt(v)} (held)", "-"
        else:
            fitted = f"{fmt(v)} +- {fmt(se, 2)}"
            z = f"{(v - paper) / se:+.1f}" if se and se > 0 and paper is not None else "-"
        first = k == 0
        rows.append(f"| {head if first else ''} | {info if first else ''} | {rmse if first else ''} "
                    f"| {p} | {fitted} | {fmt(paper)} | {z} |")
    return rows


def read_points(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--title", default="Fits beside the paper's coefficients")
    a = ap.parse_args()
    rep_path = os.path.join(a.dir, "fit_report.json")
    if not os.path.exists(rep_path) and not os.path.exists(os.path.join(a.dir, "points.csv")):
        sys.exit(f"paper_fit_table: neither {rep_path} nor points.csv in {a.dir} (run viscol calibrate into it)")
    rep = json.load(open(rep_path)) if os.path.exists(rep_path) else {"laws": {}, "data_range": {}}
    summary = {}
    if os.path.exists(os.path.join(a.dir, "summary.json")):
        summary = json.load(open(os.path.join(a.dir, "summary.json")))
    dr = rep.get("data_range", {})
    out = [f"## {a.title}", ""]
    rev = summary.get("viscol", {}).get("revision") if isinstance(summary.get("viscol"), dict) else None
    out.append(f"{dr.get('n_points')} points, I_c {fmt(dr.get('I_c_min'))} - {fmt(dr.get('I_c_max'))}, "
               f"I_v {fmt(dr.get('I_v_min_positive'))} - {fmt(dr.get('I_v_max'))} (and dry)"
               + (f"; viscol {rev}" if rev else "") + ". Fitted +- standard error (docs/calibration.md, "
               "\"Fitting method\"); \"held\": fixed at the value the fit takes from another law.")
    out.append("")
    if rep["laws"]:
        out += ["| law | points | RMSE | parameter | fitted | paper | (fitted - paper) / se |",
                "|---|---|---|---|---|---|---|"]
    for name in LAW_TITLES:
        if name in rep.get("laws", {}):
            out += law_rows(name, rep["laws"][name])
    out.append("")
    pts = read_points(os.path.join(a.dir, "points.csv"))
    if pts:
        out += ["### The points against the paper's Eq. 3.1a and Eq. 3.2", "",
                "At each point's measured I_c, I_v, with the paper's coefficients.", "",
                "| I_c | I_v | St | mu_eff | Eq. 3.1a | diff | phi_s | Eq. 3.2 | diff | Z_c | steady | strain | wall s |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        def g(r, k):
            try:
                return float(r[k])
            except (KeyError, ValueError):
                return float("nan")
        for r in sorted(pts, key=lambda r: (g(r, "I_v[1]") > 0, g(r, "I_c[1]"), g(r, "I_v[1]"))):
            Ic, Iv = g(r, "I_c[1]"), g(r, "I_v[1]")
            mu, mse = g(r, "mu_eff[1]"), g(r, "mu_eff_se[1]")
            ph, pse = g(r, "phi_s[1]"), g(r, "phi_s_se[1]")
            m31, p32 = eq31a(Ic, Iv), eq32(Ic, Iv)
            St = Ic * Ic / Iv if Iv > 0 else float("inf")
            out.append(f"| {fmt(Ic)} | {fmt(Iv) if Iv > 0 else '0'} | {fmt(St) if Iv > 0 else 'dry'} | "
                       f"{mu:.3f} +- {mse:.3f} | {m31:.3f} | {mu - m31:+.3f} | {ph:.4f} +- {pse:.4f} | "
                       f"{p32:.4f} | {ph - p32:+.4f} | {g(r, 'Z_c[1]'):.2f} | {int(g(r, 'steady[1]'))} | "
                       f"{g(r, 'strain[1]'):.1f} | {g(r, 'wall_time[s]'):.0f} |")
        out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main()
