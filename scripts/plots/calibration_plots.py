#!/usr/bin/python3
"""Figures of the calibration: the shear-cell points and the fitted laws, after the paper
(Man, Huppert, Feng & Hill), Figs. 4-9, 11, 12 and 14.

usage: /usr/bin/python3 calibration_plots.py POINTS.csv REPORT.json OUT_DIR [FIGURES]

FIGURES, optional, is a comma-separated subset of fig04,fig05,fig06,fig07,fig08,fig09,fig11,
fig12,fig14 (default: all).

POINTS.csv is the table written by viscol::calibration::write_csv (header "name[unit]",
"name_se[unit]"); REPORT.json the report of viscol::calibration::fit_all. The fitted curves
are drawn from the samples in the report ("curves"), so no law is re-implemented here; the
only formulas below are the paper's normalisations of the data (figure captions) and its
reference lines (Figs. 12, 14). A figure whose columns are absent is skipped with a message.
Exit status: 0 done (figures may be skipped), 2 bad input, 3 matplotlib missing.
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
    print(f"calibration_plots: needs numpy and matplotlib ({e})", file=sys.stderr)
    sys.exit(3)

PHI_0 = 0.74  # Bagnold's maximum static volume fraction (paper section 3.5)


def read_points(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"{path}: empty")
    names = [h.split("[")[0].strip() for h in rows[0]]
    cols = {n: [] for n in names}
    for r in rows[1:]:
        if len(r) != len(names):
            raise ValueError(f"{path}: row with {len(r)} cells, header has {len(names)}")
        for n, v in zip(names, r):
            v = v.strip()
            cols[n].append(float(v) if v and v.lower() != "nan" else math.nan)
    return {n: np.array(v, dtype=float) for n, v in cols.items()}


def has(p, *names):
    return all(n in p and np.isfinite(p[n]).any() for n in names)


def skip(fig, names):
    print(f"calibration_plots: skipped {fig}: column(s) {', '.join(names)} absent")


def curves(report, law, x=None, fixed_key=None):
    """The sampled curves of a law (optionally along x), as (fixed value, xs, ys)."""
    out = []
    for c in report.get("curves", []):
        if c["law"] != law or (x and c["x"] != x):
            continue
        fv = c["fixed"].get(fixed_key) if fixed_key else None
        out.append((fv, np.array(c["x_values"]), np.array(c["y_values"])))
    return out


def law_ok(report, law):
    return report.get("laws", {}).get(law, {}).get("status") == "ok"


def param(report, law, name, default):
    lj = report.get("laws", {}).get(law, {})
    if lj.get("status") != "ok":
        return default
    return lj["parameters"][name]["value"]


def scatter_by(ax, x, y, c, label, cmap="viridis"):
    """Scatter coloured by c on a log scale (c <= 0 in grey); returns the norm for curves."""
    pos = c > 0
    norm = None
    if pos.any():
        norm = LogNorm(vmin=np.nanmin(c[pos]), vmax=np.nanmax(c[pos]))
        sc = ax.scatter(x[pos], y[pos], c=c[pos], cmap=cmap, norm=norm, s=18, edgecolors="k", linewidths=0.3)
        plt.colorbar(sc, ax=ax, label=label)
    if (~pos).any():
        ax.scatter(x[~pos], y[~pos], c="0.6", s=18, edgecolors="k", linewidths=0.3, label=f"{label} = 0")
    return norm


def draw_family(ax, report, law, x, fixed_key, norm, cmap="viridis", style="-"):
    cm = plt.get_cmap(cmap)
    for fv, xs, ys in curves(report, law, x, fixed_key):
        if fv is None:
            continue
        if fv > 0 and norm is not None and norm.vmin / 3 <= fv <= norm.vmax * 3:
            ax.plot(xs, ys, style, color=cm(norm(min(max(fv, norm.vmin), norm.vmax))), lw=1)
        elif fv == 0:
            ax.plot(xs, ys, "--", color="r", lw=1.2, label=f"{law}, {fixed_key} = 0")


def save(fig, out, name, written):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def fig04(p, report, out, written):
    if not has(p, "I_c", "I_v", "mu_eff", "phi_s"):
        return skip("fig04", ["I_c", "I_v", "mu_eff", "phi_s"])
    sel = report.get("selection", {})
    dry = p["I_v"] <= sel.get("dry_I_v_max", 1e-3)
    visc = p["I_c"] <= sel.get("viscous_I_c_max", 0.01)
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    for a, (mask, xk, yk, law, title) in zip(
        ax.flat,
        [(dry, "I_c", "mu_eff", "jop_mu", "(a) dry"), (dry, "I_c", "phi_s", "jop_phi", "(b) dry"),
         (visc, "I_v", "mu_eff", "boyer_mu", "(c) I_c <= %g" % sel.get("viscous_I_c_max", 0.01)),
         (visc, "I_v", "phi_s", "boyer_phi", "(d) I_c <= %g" % sel.get("viscous_I_c_max", 0.01))]):
        m = mask & np.isfinite(p[yk]) & (p[xk] > 0)
        a.errorbar(p[xk][m], p[yk][m], yerr=p.get(yk + "_se", np.full_like(p[yk], np.nan))[m],
                   fmt="o", ms=4, mfc="none", label="DEM")
        for _, xs, ys in curves(report, law):
            a.plot(xs, ys, "r--", label=f"{law} fit")
        a.set_xscale("log")
        a.set_xlabel(xk)
        a.set_ylabel(yk)
        a.set_title(title)
        a.legend(fontsize=8)
    save(fig, out, "fig04_dry_and_viscous.png", written)


def fig_by(p, report, out, written, yk, law2d, law_c, law_v, name):
    if not has(p, "I_c", "I_v", yk):
        return skip(name, ["I_c", "I_v", yk])
    m = np.isfinite(p[yk]) & (p["I_c"] > 0)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
    norm = scatter_by(ax[0], p["I_c"][m], p[yk][m], p["I_v"][m], "I_v")
    draw_family(ax[0], report, law2d, "I_c", "I_v", norm)
    for _, xs, ys in curves(report, law_c):
        ax[0].plot(xs, ys, "k:", lw=1.5, label=f"{law_c} fit")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("I_c")
    ax[0].set_ylabel(yk)
    ax[0].legend(fontsize=8)
    mv = m & (p["I_v"] > 0)
    norm = scatter_by(ax[1], p["I_v"][mv], p[yk][mv], p["I_c"][mv], "I_c", cmap="plasma")
    draw_family(ax[1], report, law2d, "I_v", "I_c", norm, cmap="plasma")
    for _, xs, ys in curves(report, law_v):
        ax[1].plot(xs, ys, "k:", lw=1.5, label=f"{law_v} fit")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("I_v")
    ax[1].set_ylabel(yk)
    ax[1].legend(fontsize=8)
    save(fig, out, name, written)


def fig05(p, report, out, written):
    if not has(p, "G", "phi_s", "mu_eff"):
        return skip("fig05", ["G", "phi_s", "mu_eff"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    m = np.isfinite(p["phi_s"]) & (p["G"] > 0)
    ax[0].scatter(p["G"][m], p["phi_s"][m], s=14, c="C0")
    for _, xs, ys in curves(report, "ge_phi", "G"):
        ax[0].plot(xs, ys, "r--", label="ge_phi fit")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("G")
    ax[0].set_ylabel("phi_s")
    ax[0].legend(fontsize=8)
    # x = A G^0.5 of the fitted A: recovered from the fitted values, mu_fit = mu_c (1 + A G^0.5).
    lj = report.get("laws", {}).get("ge_mu", {})
    if lj.get("status") == "ok" and "rows" in lj:
        rows = np.array(lj["rows"], dtype=int)
        y = p["mu_eff"][rows]
        fitted = y - np.array(lj["residuals"])
        X = fitted / lj["parameters"]["mu_c"]["value"] - 1
        ax[1].scatter(X, y, s=14, c="C1")
        for _, xs, ys in curves(report, "ge_mu", "A_sqrtG"):
            ax[1].plot(xs, ys, "r--", label="ge_mu fit")
        ax[1].set_xscale("log")
        ax[1].legend(fontsize=8)
    else:
        ax[1].text(0.5, 0.5, "ge_mu not fitted", ha="center", transform=ax[1].transAxes)
    ax[1].set_xlabel("A G^0.5 (fitted A)")
    ax[1].set_ylabel("mu_eff")
    save(fig, out, "fig05_ge.png", written)


def fig08(p, report, out, written):
    if not has(p, "I_c", "I_v", "mu_eff", "phi_s"):
        return skip("fig08", ["I_c", "I_v", "mu_eff", "phi_s"])
    ch = report.get("chosen", {}).get("parameters")
    if not ch:
        return print("calibration_plots: skipped fig08: the chosen law was not fitted")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    # mu_inert = mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c)   (paper Fig. 8 caption)
    Ic, Iv = p["I_c"], p["I_v"]
    mu_inert = ch["mu_1c"] + (ch["mu_2c"] - ch["mu_1c"]) * Ic / (Ic + ch["I_c0"])
    m = Iv > 0
    ax[0].scatter(Iv[m], (p["mu_eff"] - mu_inert)[m], s=14, c="C0", label="DEM")
    for law, style in (("eq3_1a_mu", "k--"), ("eq3_1b_mu", "r-.")):
        if law_ok(report, law):
            mu1 = report["laws"][law]["parameters"]["mu_1c"]["value"]
            for fv, xs, ys in curves(report, law, "I_v", "I_c"):
                if fv == 0:
                    ax[0].plot(xs, ys - mu1, style, label=f"{law} viscous part")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("I_v")
    ax[0].set_ylabel("mu_F = mu_eff - mu_inert")
    ax[0].legend(fontsize=8)
    # phi_s (1 + beta_v I_v^(0.5 + I_c)) vs I_c   (paper Fig. 8b)
    ax[1].scatter(Ic, p["phi_s"] * (1 + ch["beta_v"] * Iv ** (0.5 + Ic)), s=14, c="C1")
    for fv, xs, ys in curves(report, "eq3_2_phi", "I_c", "I_v"):
        if fv == 0:
            ax[1].plot(xs, ys, "b--", label="phi_m / (1 + beta_c I_c)")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("I_c")
    ax[1].set_ylabel("phi_s (1 + beta_v I_v^(0.5 + I_c))")
    ax[1].legend(fontsize=8)
    save(fig, out, "fig08_mu_F_and_phi_collapse.png", written)


def fig09(p, report, out, written):
    if not has(p, "I_c", "I_v", "mu_eff", "phi_s"):
        return skip("fig09", ["I_c", "I_v", "mu_eff", "phi_s"])
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.5))
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_st = np.where(p["I_c"] > 0, p["I_v"] / p["I_c"] ** 2, np.nan)
    for a, (c, label) in zip(ax, ((p["I_c"], "I_c"), (p["I_v"], "I_v"), (inv_st, "St^-1"))):
        scatter_by(a, p["phi_s"], p["mu_eff"], c, label)
        for mu_law, phi_law, x, style in (("jop_mu", "jop_phi", None, "k-"),
                                          ("trulsson_mu", "trulsson_phi", "I_v", "b-"),
                                          ("boyer_mu", "boyer_phi", None, "r--")):
            cm, cp = curves(report, mu_law, x, "I_c"), curves(report, phi_law, x, "I_c")
            cm = [c for c in cm if c[0] in (None, 0)]
            cp = [c for c in cp if c[0] in (None, 0)]
            if cm and cp:
                a.plot(cp[0][2], cm[0][2], style, lw=1.2, label=f"{mu_law}[{phi_law}]")
        a.set_xlabel("phi_s")
        a.set_ylabel("mu_eff")
        a.set_ylim(0, max(1.0, 1.1 * np.nanmax(p["mu_eff"])))
        a.legend(fontsize=7)
    save(fig, out, "fig09_mu_vs_phi.png", written)


def fig11(p, report, out, written):
    if not has(p, "tau_c", "tau_v", "sigma", "phi_s", "I_c", "I_v"):
        return skip("fig11", ["tau_c", "tau_v", "sigma", "phi_s", "I_c", "I_v"])
    alpha = param(report, "eq3_5_fc", "alpha", 1.0)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    # tau_c / [alpha rho_p (d gamma_dot)^2 + eta_f gamma_dot] = (tau_c / sigma) / (alpha I_c^2 + I_v)
    nc = p["tau_c"] / p["sigma"] / (alpha * p["I_c"] ** 2 + p["I_v"])
    scatter_by(ax[0], p["phi_s"], nc, p["I_v"], "I_v")
    for _, xs, ys in curves(report, "eq3_5_fc", "phi_s"):
        ax[0].plot(xs, ys, "b--", label="f_c fit")
    ax[0].set_yscale("log")
    ax[0].set_xlabel("phi_s")
    ax[0].set_ylabel("tau_c / (alpha rho_p d^2 gamma_dot^2 + eta_f gamma_dot)")
    ax[0].set_title("alpha = %.3g (eq3_5_fc fit)" % alpha, fontsize=9)
    ax[0].legend(fontsize=8)
    m = p["I_v"] > 0
    nv = p["tau_v"][m] / (p["sigma"][m] * p["I_v"][m])  # tau_v / (eta_f gamma_dot)
    scatter_by(ax[1], p["phi_s"][m], nv, p["I_v"][m], "I_v")
    for _, xs, ys in curves(report, "eq3_5_fv", "phi_s"):
        ax[1].plot(xs, ys, "r--", label="f_v fit")
    ax[1].set_yscale("log")
    ax[1].set_xlabel("phi_s")
    ax[1].set_ylabel("tau_v / (eta_f gamma_dot)")
    ax[1].legend(fontsize=8)
    save(fig, out, "fig11_stress_partition.png", written)


def fig12(p, report, out, written):
    if not has(p, "Z_c", "phi_s", "phi_NR", "I_c", "I_v"):
        return skip("fig12", ["Z_c", "phi_s", "phi_NR", "I_c", "I_v"])
    fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))
    scatter_by(ax[0, 0], p["phi_s"], p["Z_c"], p["I_c"], "I_c")
    scatter_by(ax[0, 1], p["phi_s"], p["Z_c"], p["I_v"], "I_v")
    for a in ax[0]:
        a.set_xlabel("phi_s")
        a.set_ylabel("Z_c")
    m = p["I_v"] > 0
    scatter_by(ax[1, 0], p["I_v"][m], ((p["phi_s"] - p["phi_NR"]) / p["phi_s"])[m], p["I_c"][m], "I_c")
    ax[1, 0].set_xscale("log")
    ax[1, 0].set_xlabel("I_v")
    ax[1, 0].set_ylabel("(phi_s - phi_NR) / phi_s")
    scatter_by(ax[1, 1], p["phi_NR"], p["Z_c"], p["I_v"], "I_v")
    x = np.linspace(0, 0.5, 20)
    ax[1, 1].plot(x, 6.5 * x, "k--", label="Z_c = 6.5 phi_NR (paper)")
    ax[1, 1].set_xlabel("phi_NR")
    ax[1, 1].set_ylabel("Z_c")
    ax[1, 1].legend(fontsize=8)
    save(fig, out, "fig12_fabric.png", written)


def fig14(p, report, out, written):
    if not has(p, "T_g", "sigma", "phi_s", "I_c", "I_v", "mu_eff"):
        return skip("fig14", ["T_g", "sigma", "phi_s", "I_c", "I_v", "mu_eff"])
    phi_m = param(report, "eq3_2_phi", "phi_m", 0.605)
    tg = p["T_g"] / p["sigma"]
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.5))
    # T_g / (rho_p gamma_dot^2 d^2) = (T_g / sigma) / I_c^2 vs phi_m - phi_s   (paper Fig. 14a)
    gap = phi_m - p["phi_s"]
    m = (gap > 0) & (p["I_c"] > 0)
    scatter_by(ax[0], gap[m], tg[m] / p["I_c"][m] ** 2, p["I_v"][m], "I_v")
    g = np.logspace(-3, 0, 40)
    ax[0].plot(g, g ** -0.88 / 55, "b--", label="(1/55)(phi_m - phi)^-0.88 (paper)")
    ax[0].plot(g, 200 * g ** 3.5, "r--", label="200 (phi_m - phi)^3.5 (paper)")
    ax[0].set_xscale("log")
    ax[0].set_yscale("log")
    ax[0].set_xlabel("phi_m - phi_s  (phi_m = %.4g)" % phi_m)
    ax[0].set_ylabel("T_g / (rho_p gamma_dot^2 d^2)")
    ax[0].legend(fontsize=7)
    # Bagnold: lambda = 1 / ((phi_0/phi)^(1/3) - 1); Ba = lambda^0.5 rho d^2 gamma_dot / eta_f
    # = lambda^0.5 I_c^2 / I_v; T_g rho d^2 / (lambda eta_f^2) = (T_g / sigma)(I_c / I_v)^2 / lambda.
    lam = 1 / ((PHI_0 / p["phi_s"]) ** (1 / 3) - 1)
    mv = (p["I_v"] > 0) & (p["I_c"] > 0)
    ba = np.sqrt(lam[mv]) * p["I_c"][mv] ** 2 / p["I_v"][mv]
    ax[1].scatter(ba, tg[mv] * (p["I_c"][mv] / p["I_v"][mv]) ** 2 / lam[mv], s=14)
    b = np.logspace(np.log10(np.nanmin(ba)), np.log10(np.nanmax(ba)), 20) if mv.any() else np.array([1, 10])
    ax[1].plot(b, b ** 2, "k--", label="~ Ba^2")
    ax[1].set_xscale("log")
    ax[1].set_yscale("log")
    ax[1].set_xlabel("Ba")
    ax[1].set_ylabel("T_g rho_p d^2 / (lambda eta_f^2)")
    ax[1].legend(fontsize=8)
    scatter_by(ax[2], p["I_c"], p["mu_eff"] * tg ** (1 / 6), p["I_v"], "I_v")
    ax[2].set_xscale("log")
    ax[2].set_xlabel("I_c")
    ax[2].set_ylabel("mu_eff (T_g / sigma)^(1/6)")
    save(fig, out, "fig14_temperature.png", written)


def main(argv):
    if len(argv) not in (4, 5):
        print(__doc__, file=sys.stderr)
        return 2
    figures = {
        "fig04": lambda: fig04(p, report, out, written),
        "fig05": lambda: fig05(p, report, out, written),
        "fig06": lambda: fig_by(p, report, out, written, "mu_eff", "eq3_1a_mu", "jop_mu", "boyer_mu", "fig06_mu.png"),
        "fig07": lambda: fig_by(p, report, out, written, "phi_s", "eq3_2_phi", "jop_phi", "boyer_phi", "fig07_phi.png"),
        "fig08": lambda: fig08(p, report, out, written),
        "fig09": lambda: fig09(p, report, out, written),
        "fig11": lambda: fig11(p, report, out, written),
        "fig12": lambda: fig12(p, report, out, written),
        "fig14": lambda: fig14(p, report, out, written),
    }
    wanted = argv[4].split(",") if len(argv) == 5 and argv[4] else list(figures)
    unknown = [w for w in wanted if w not in figures]
    if unknown:
        print(f"calibration_plots: unknown figure(s) {', '.join(unknown)}; known: {', '.join(figures)}",
              file=sys.stderr)
        return 2
    out = argv[3]
    written = []
    try:
        p = read_points(argv[1])
        with open(argv[2]) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        print(f"calibration_plots: {e}", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    for w in wanted:
        figures[w]()
    for w in written:
        print(f"calibration_plots: wrote {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
