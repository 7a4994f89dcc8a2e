#!/usr/bin/python3
"""Figures of the calibration: the shear-cell points and the fitted laws, after the paper
(Man, Huppert, Feng & Hill), Figs. 4-9, 11, 12 and 14.

usage: /usr/bin/python3 calibration_plots.py [--paper-laws] POINTS.csv REPORT.json OUT_DIR [FIGURES]

FIGURES, optional, is a comma-separated subset of fig04,fig05,fig06,fig07,fig08,fig09,fig11,
fig12,fig14 (default: all). --paper-laws (anywhere on the line) also draws the paper's own
curves, with its published coefficients (class Paper below), in thick black dashed styles beside
the fitted laws (figs. 4-9, 11), and the DEM points of Figs. 5b and 8 once more, as open black
markers, normalised with the paper's coefficients; the script then prints the figures it drew
them on ("calibration_plots: paper laws drawn on fig04, ...").

POINTS.csv is the table written by viscol::calibration::write_csv (header "name[unit]",
"name_se[unit]"); REPORT.json the report of viscol::calibration::fit_all. The fitted curves
are drawn from the samples in the report ("curves"), so no fitted law is re-implemented here;
the only formulas below are the paper's normalisations of the data (figure captions), its
reference lines (Figs. 12, 14) and, for --paper-laws, its laws at its own coefficients. A
figure whose columns are absent is skipped with a message.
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
BOYER_EINSTEIN = 2.5  # the 5/2 of phi_m I_v^0.5 in Boyer et al. (2011), paper Table 1 row 2, Eq. 3.1b


class Paper:
    """The paper's published coefficients, drawn with --paper-laws."""

    # Table 1 row 1 (Jop et al. 2006), Fig. 4a,b: mu = mu_1c + (mu_2c - mu_1c)/(1 + I_c0/I_c),
    # phi = phi_m/(1 + beta_c I_c). The same mu_inert is the inertial part of Eqs. 3.1a,b (Fig. 8a
    # caption), the same phi_m, beta_c enter Eq. 3.2 (Fig. 8b).
    mu_1c, mu_2c, I_c0 = 0.265, 0.625, 0.35
    phi_m, beta_c = 0.605, 0.25
    # Table 1 row 2 (Boyer et al. 2011), Fig. 4c,d: mu = mu_1v + delta_mu_v/(1 + I_v0_boyer/I_v)
    # + I_v + 5/2 phi_m I_v^0.5, phi = phi_m/(1 + beta_v I_v^0.5); beta_v is also Eq. 3.2's.
    mu_1v, delta_mu_v, I_v0_boyer = 0.265, 0.36, 0.035
    beta_v = 0.78
    # Eq. 3.1a: fluid part mu_3v/(1 + I_v0/I_v) (Eq. 3.1b's fluid part is Boyer's I_v + 5/2 phi_m I_v^0.5).
    mu_3v, I_v0 = 1.1, 0.05
    # Table 1 row 3 (Trulsson et al. 2012), Fig. 9: mu = mu_1s + (mu_2s - mu_1s)/(1 + (I_s0/I_s)^0.5),
    # phi = phi_m/(1 + beta_s1 I_s^0.5), I_s = I_v + alpha_s I_c.
    mu_1s, mu_2s, I_s0, beta_s1, alpha_s = 0.265, 2.2, 0.25, 0.80, 0.03
    # Table 1 row 5 (Ge et al. 2023), Fig. 5: mu = mu_c (1 + A G^0.5), A from the table's A column
    # (Eq. 2.8 with the paper's a_v, delta_a, c); phi = phi_m/(1 + b_phi G^0.5) (Table 1 prints
    # phi_m (1 + b_phi G^0.5); the sign as in the law registry, docs/calibration.md).
    mu_c_ge, b_phi = 0.265, 0.188
    # Caption of Fig. 11 (Eq. 3.5's f_c, f_v): f_c = k_c (phi_m - phi)^-n_c, f_v = k_v (phi_m - phi)^-n_v,
    # the latter stated for phi_s < f_v_phi_max.
    k_c, n_c = 1 / 55, 2.6
    k_v, n_v, f_v_phi_max = 1 / 15, 2.0, 0.5


# The paper's curves: black, wider than the fitted lines (lw <= 1.5), dashed (then dash-dot, dotted
# where a panel has several; dash lengths are in line widths).
PAPER_STYLES = ({"color": "k", "ls": (0, (3.5, 1.5)), "lw": 2.2},
                {"color": "k", "ls": (0, (3.5, 1.5, 1, 1.5)), "lw": 2.2},
                {"color": "k", "ls": (0, (1, 1.5)), "lw": 2.2})
PAPER_POINTS = {"s": 16, "facecolors": "none", "edgecolors": "k", "linewidths": 0.6}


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


def saturating(a, I0, I):
    """a / (1 + I0 / I), written a I / (I + I0): exact at I = 0."""
    return a * I / (I + I0)


def mu_inert(Ic, mu_1c, mu_2c, I_c0):
    """mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c): Jop's law, the inertial part of Eqs. 3.1a,b."""
    return mu_1c + saturating(mu_2c - mu_1c, I_c0, Ic)


def phi_over(phi_m, beta, J):
    """phi_m / (1 + beta J): the phi laws of Table 1 (J = I_c, I_v^0.5, I_s^0.5, G^0.5)."""
    return phi_m / (1 + beta * J)


def boyer_fluid(Iv, phi_m):
    """I_v + 5/2 phi_m I_v^0.5: Boyer's viscous term, the fluid part of Eq. 3.1b."""
    return Iv + BOYER_EINSTEIN * phi_m * np.sqrt(Iv)


def phi_collapse(phi, Ic, Iv, beta_v):
    """phi_s (1 + beta_v I_v^(0.5 + I_c)): Eq. 3.2 without its I_v factor (paper Fig. 8b)."""
    return phi * (1 + beta_v * Iv ** (0.5 + Ic))


def power_gap(k, n, phi_m, phi):
    """k (phi_m - phi)^-n: f_c, f_v of the caption of Fig. 11."""
    return k * (phi_m - phi) ** -n


P = Paper
# The paper's laws, by the registry name of the law fitted in the same place: (label, law of x).
PAPER_LAWS = {
    "jop_mu": ("paper Table 1 (Jop)", lambda I: mu_inert(I, P.mu_1c, P.mu_2c, P.I_c0)),
    "jop_phi": ("paper Table 1 (Jop)", lambda I: phi_over(P.phi_m, P.beta_c, I)),
    "boyer_mu": ("paper Table 1 (Boyer)",
                 lambda I: P.mu_1v + saturating(P.delta_mu_v, P.I_v0_boyer, I) + boyer_fluid(I, P.phi_m)),
    "boyer_phi": ("paper Table 1 (Boyer)", lambda I: phi_over(P.phi_m, P.beta_v, np.sqrt(I))),
    "trulsson_mu": ("paper Table 1 (Trulsson)",  # of I_s
                    lambda I: P.mu_1s + (P.mu_2s - P.mu_1s) / (1 + np.sqrt(P.I_s0 / I))),
    "trulsson_phi": ("paper Table 1 (Trulsson)", lambda I: phi_over(P.phi_m, P.beta_s1, np.sqrt(I))),
    "ge_phi": ("paper Table 1 (Ge)", lambda G: phi_over(P.phi_m, P.b_phi, np.sqrt(G))),
    "ge_mu": ("paper Table 1 (Ge): %g (1 + A G^0.5)" % P.mu_c_ge, lambda X: P.mu_c_ge * (1 + X)),  # of A G^0.5
    # Figs. 8a and 8b: the fluid parts of Eqs. 3.1a, b (of I_v) and Eq. 3.2 at I_v = 0 (of I_c).
    "eq3_1a_mu": ("paper Eq. 3.1a: %g/(1 + %g/I_v)" % (P.mu_3v, P.I_v0),
                  lambda Iv: saturating(P.mu_3v, P.I_v0, Iv)),
    "eq3_1b_mu": ("paper Eq. 3.1b: I_v + %g x %g I_v^0.5" % (BOYER_EINSTEIN, P.phi_m),
                  lambda Iv: boyer_fluid(Iv, P.phi_m)),
    "eq3_2_phi": ("paper Eq. 3.2: %g/(1 + %g I_c)" % (P.phi_m, P.beta_c),
                  lambda Ic: phi_over(P.phi_m, P.beta_c, Ic)),
    "eq3_5_fc": ("paper Fig. 11: (1/%g)(%g - phi)^-%g" % (1 / P.k_c, P.phi_m, P.n_c),
                 lambda phi: power_gap(P.k_c, P.n_c, P.phi_m, phi)),
    "eq3_5_fv": ("paper Fig. 11: (1/%g)(%g - phi)^-%g, for phi_s < %g" % (1 / P.k_v, P.phi_m, P.n_v, P.f_v_phi_max),
                 lambda phi: power_gap(P.k_v, P.n_v, P.phi_m, phi)),
}


def log_span(x, n=60):
    """n log-spaced values over the positive finite x (1e-4 .. 1 when there are none)."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x) & (x > 0)]
    lo, hi = (np.min(x), np.max(x)) if x.size else (1e-4, 1.0)
    return np.logspace(np.log10(lo), np.log10(hi), n)


def paper_line(ax, paper, fig, x, y, label, style=0):
    """One of the paper's curves, recorded in paper (the figures drawn on)."""
    ax.plot(x, y, label=label, **PAPER_STYLES[style])
    if fig not in paper:
        paper.append(fig)


def paper_law(ax, paper, fig, law, x, style=0):
    label, f = PAPER_LAWS[law]
    paper_line(ax, paper, fig, x, f(x), label, style)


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


def fig04(p, report, out, written, paper=None):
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
        if paper is not None:
            paper_law(a, paper, "fig04", law, log_span(p[xk][m]))
        a.set_xscale("log")
        a.set_xlabel(xk)
        a.set_ylabel(yk)
        a.set_title(title)
        a.legend(fontsize=8)
    save(fig, out, "fig04_dry_and_viscous.png", written)


def fig_by(p, report, out, written, yk, law2d, law_c, law_v, name, paper=None):
    if not has(p, "I_c", "I_v", yk):
        return skip(name, ["I_c", "I_v", yk])
    m = np.isfinite(p[yk]) & (p["I_c"] > 0)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
    norm = scatter_by(ax[0], p["I_c"][m], p[yk][m], p["I_v"][m], "I_v")
    draw_family(ax[0], report, law2d, "I_c", "I_v", norm)
    for _, xs, ys in curves(report, law_c):
        ax[0].plot(xs, ys, "k:", lw=1.5, label=f"{law_c} fit")
    if paper is not None:
        paper_law(ax[0], paper, name[:5], law_c, log_span(p["I_c"][m]))
    ax[0].set_xscale("log")
    ax[0].set_xlabel("I_c")
    ax[0].set_ylabel(yk)
    ax[0].legend(fontsize=8)
    mv = m & (p["I_v"] > 0)
    norm = scatter_by(ax[1], p["I_v"][mv], p[yk][mv], p["I_c"][mv], "I_c", cmap="plasma")
    draw_family(ax[1], report, law2d, "I_v", "I_c", norm, cmap="plasma")
    for _, xs, ys in curves(report, law_v):
        ax[1].plot(xs, ys, "k:", lw=1.5, label=f"{law_v} fit")
    if paper is not None:
        paper_law(ax[1], paper, name[:5], law_v, log_span(p["I_v"][mv]))
    ax[1].set_xscale("log")
    ax[1].set_xlabel("I_v")
    ax[1].set_ylabel(yk)
    ax[1].legend(fontsize=8)
    save(fig, out, name, written)


def fig05(p, report, out, written, paper=None):
    if not has(p, "G", "phi_s", "mu_eff"):
        return skip("fig05", ["G", "phi_s", "mu_eff"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    m = np.isfinite(p["phi_s"]) & (p["G"] > 0)
    ax[0].scatter(p["G"][m], p["phi_s"][m], s=14, c="C0")
    for _, xs, ys in curves(report, "ge_phi", "G"):
        ax[0].plot(xs, ys, "r--", label="ge_phi fit")
    if paper is not None:
        paper_law(ax[0], paper, "fig05", "ge_phi", log_span(p["G"][m]))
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
    if paper is not None and has(p, "A"):
        # the paper's abscissa: the table's A (Eq. 2.8 with the paper's a_v, delta_a, c)
        X = p["A"] * np.sqrt(p["G"])
        mp = np.isfinite(p["mu_eff"]) & (X > 0)
        ax[1].scatter(X[mp], p["mu_eff"][mp], label="DEM at the paper's A", **PAPER_POINTS)
        paper_law(ax[1], paper, "fig05", "ge_mu", log_span(X[mp]))
        ax[1].set_xscale("log")
        ax[1].legend(fontsize=8)
    ax[1].set_xlabel("A G^0.5 (fitted A)")
    ax[1].set_ylabel("mu_eff")
    save(fig, out, "fig05_ge.png", written)


def fig08(p, report, out, written, paper=None):
    if not has(p, "I_c", "I_v", "mu_eff", "phi_s"):
        return skip("fig08", ["I_c", "I_v", "mu_eff", "phi_s"])
    ch = report.get("chosen", {}).get("parameters")
    if not ch:
        return print("calibration_plots: skipped fig08: the chosen law was not fitted")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    # mu_inert = mu_1c + (mu_2c - mu_1c) / (1 + I_c0 / I_c)   (paper Fig. 8 caption)
    Ic, Iv = p["I_c"], p["I_v"]
    m = Iv > 0
    ax[0].scatter(Iv[m], (p["mu_eff"] - mu_inert(Ic, ch["mu_1c"], ch["mu_2c"], ch["I_c0"]))[m], s=14, c="C0",
                  label="DEM")
    for law, style in (("eq3_1a_mu", "k--"), ("eq3_1b_mu", "r-.")):
        if law_ok(report, law):
            mu1 = report["laws"][law]["parameters"]["mu_1c"]["value"]
            for fv, xs, ys in curves(report, law, "I_v", "I_c"):
                if fv == 0:
                    ax[0].plot(xs, ys - mu1, style, label=f"{law} viscous part")
    if paper is not None:
        ax[0].scatter(Iv[m], (p["mu_eff"] - mu_inert(Ic, P.mu_1c, P.mu_2c, P.I_c0))[m], label="DEM - paper's mu_inert",
                      **PAPER_POINTS)
        for style, law in enumerate(("eq3_1a_mu", "eq3_1b_mu")):
            paper_law(ax[0], paper, "fig08", law, log_span(Iv[m]), style)
    ax[0].set_xscale("log")
    ax[0].set_xlabel("I_v")
    ax[0].set_ylabel("mu_F = mu_eff - mu_inert")
    ax[0].legend(fontsize=8)
    # phi_s (1 + beta_v I_v^(0.5 + I_c)) vs I_c   (paper Fig. 8b)
    ax[1].scatter(Ic, phi_collapse(p["phi_s"], Ic, Iv, ch["beta_v"]), s=14, c="C1")
    for fv, xs, ys in curves(report, "eq3_2_phi", "I_c", "I_v"):
        if fv == 0:
            ax[1].plot(xs, ys, "b--", label="phi_m / (1 + beta_c I_c)")
    if paper is not None:
        ax[1].scatter(Ic, phi_collapse(p["phi_s"], Ic, Iv, P.beta_v), label="DEM at the paper's beta_v",
                      **PAPER_POINTS)
        paper_law(ax[1], paper, "fig08", "eq3_2_phi", log_span(Ic))
    ax[1].set_xscale("log")
    ax[1].set_xlabel("I_c")
    ax[1].set_ylabel("phi_s (1 + beta_v I_v^(0.5 + I_c))")
    ax[1].legend(fontsize=8)
    save(fig, out, "fig08_mu_F_and_phi_collapse.png", written)


def fig09(p, report, out, written, paper=None):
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
        if paper is not None:
            # mu[phi] along I_c, I_s = I_v + alpha_s I_c, I_v over the data's ranges
            for style, (law, I) in enumerate((("jop", p["I_c"]), ("trulsson", p["I_v"] + P.alpha_s * p["I_c"]),
                                              ("boyer", p["I_v"]))):
                label, mu = PAPER_LAWS[law + "_mu"]
                xs = log_span(I)
                paper_line(a, paper, "fig09", PAPER_LAWS[law + "_phi"][1](xs), mu(xs), label + " mu[phi]", style)
        a.set_xlabel("phi_s")
        a.set_ylabel("mu_eff")
        a.set_ylim(0, max(1.0, 1.1 * np.nanmax(p["mu_eff"])))
        a.legend(fontsize=7)
    save(fig, out, "fig09_mu_vs_phi.png", written)


def fig11(p, report, out, written, paper=None):
    if not has(p, "tau_c", "tau_v", "sigma", "phi_s", "I_c", "I_v"):
        return skip("fig11", ["tau_c", "tau_v", "sigma", "phi_s", "I_c", "I_v"])
    alpha = param(report, "eq3_5_fc", "alpha", 1.0)
    phi_m = param(report, "eq3_2_phi", "phi_m", P.phi_m)
    fig, axes = plt.subplots(1, 3, figsize=(16.5, 4.5))
    # Paper Fig. 11a: tau_c / [alpha rho_p (d gamma_dot)^2] = (tau_c / sigma) / (alpha I_c^2),
    # inset against phi_m - phi_s (log-log).
    a = axes[0]
    m = p["I_c"] > 0
    ni = p["tau_c"][m] / p["sigma"][m] / (alpha * p["I_c"][m] ** 2)
    scatter_by(a, p["phi_s"][m], ni, p["I_v"][m], "I_v")
    a.set_yscale("log")
    a.set_xlabel("phi_s")
    a.set_ylabel("tau_c / (alpha rho_p d^2 gamma_dot^2)")
    a.set_title("(a) alpha = %.3g" % alpha, fontsize=9)
    gap = phi_m - p["phi_s"][m]
    g = gap > 0
    if g.any():
        ins = a.inset_axes([0.52, 0.52, 0.45, 0.45])
        ins.scatter(gap[g], ni[g], s=6, c="0.3")
        ins.set_xscale("log")
        ins.set_yscale("log")
        ins.set_xlabel("phi_m - phi_s  (phi_m = %.3g)" % phi_m, fontsize=6)
        ins.tick_params(labelsize=6)
    ax = axes[1:]
    # tau_c / [alpha rho_p (d gamma_dot)^2 + eta_f gamma_dot] = (tau_c / sigma) / (alpha I_c^2 + I_v)
    nc = p["tau_c"] / p["sigma"] / (alpha * p["I_c"] ** 2 + p["I_v"])
    scatter_by(ax[0], p["phi_s"], nc, p["I_v"], "I_v")
    for _, xs, ys in curves(report, "eq3_5_fc", "phi_s"):
        ax[0].plot(xs, ys, "b--", label="f_c fit")
    # The paper's f_c, f_v: over the data's phi_s, ending 0.005 below the paper's phi_m as the
    # report's sampled f_c, f_v end below theirs.
    phis = None
    if paper is not None:
        end = P.phi_m - 0.005
        below = p["phi_s"][np.isfinite(p["phi_s"]) & (p["phi_s"] < end)]
        phis = np.linspace(np.min(below), end, 80) if below.size else None
    if phis is not None:
        paper_law(ax[0], paper, "fig11", "eq3_5_fc", phis)
    ax[0].set_yscale("log")
    ax[0].set_xlabel("phi_s")
    ax[0].set_ylabel("tau_c / (alpha rho_p d^2 gamma_dot^2 + eta_f gamma_dot)")
    ax[0].set_title("(b) alpha = %.3g (eq3_5_fc fit)" % alpha, fontsize=9)
    ax[0].legend(fontsize=8)
    m = p["I_v"] > 0
    nv = p["tau_v"][m] / (p["sigma"][m] * p["I_v"][m])  # tau_v / (eta_f gamma_dot)
    scatter_by(ax[1], p["phi_s"][m], nv, p["I_v"][m], "I_v")
    for _, xs, ys in curves(report, "eq3_5_fv", "phi_s"):
        ax[1].plot(xs, ys, "r--", label="f_v fit")
    if phis is not None:
        paper_law(ax[1], paper, "fig11", "eq3_5_fv", phis)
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
    # Inset (paper Fig. 14c): (mu_eff - mu_F)(T_g / sigma)^(1/6), mu_F = mu_3v / (1 + I_v0 / I_v)
    # the fluid part of Eq. 3.1a (the fitted mu_3v, I_v0; the paper's 1.1, 0.05 without a fit).
    mu_3v = param(report, "eq3_1a_mu", "mu_3v", P.mu_3v)
    I_v0 = param(report, "eq3_1a_mu", "I_v0", P.I_v0)
    mf = (p["I_c"] > 0) & np.isfinite(p["mu_eff"]) & np.isfinite(tg)
    if mf.any():
        ins = ax[2].inset_axes([0.14, 0.5, 0.38, 0.45])
        ins.scatter(p["I_c"][mf], (p["mu_eff"][mf] - saturating(mu_3v, I_v0, p["I_v"][mf])) * tg[mf] ** (1 / 6),
                    s=6, c="0.3")
        ins.set_xscale("log")
        ins.set_ylabel("(mu_eff - mu_F)(T_g/sigma)^(1/6)", fontsize=5)
        ins.tick_params(labelsize=6)
        ax[2].set_title("inset: mu_F = %.3g / (1 + %.3g / I_v) (Eq. 3.1a's fluid part)" % (mu_3v, I_v0),
                        fontsize=8)
    save(fig, out, "fig14_temperature.png", written)


def main(argv):
    # None: the paper's laws are not drawn; else the figures they were drawn on
    paper = [] if "--paper-laws" in argv[1:] else None
    argv = [a for a in argv if a != "--paper-laws"]
    options = [a for a in argv[1:] if a.startswith("--")]
    if options or len(argv) not in (4, 5):
        if options:
            print(f"calibration_plots: unknown option(s) {', '.join(options)}; known: --paper-laws", file=sys.stderr)
        print(__doc__, file=sys.stderr)
        return 2
    figures = {
        "fig04": lambda: fig04(p, report, out, written, paper),
        "fig05": lambda: fig05(p, report, out, written, paper),
        "fig06": lambda: fig_by(p, report, out, written, "mu_eff", "eq3_1a_mu", "jop_mu", "boyer_mu", "fig06_mu.png",
                                paper),
        "fig07": lambda: fig_by(p, report, out, written, "phi_s", "eq3_2_phi", "jop_phi", "boyer_phi", "fig07_phi.png",
                                paper),
        "fig08": lambda: fig08(p, report, out, written, paper),
        "fig09": lambda: fig09(p, report, out, written, paper),
        "fig11": lambda: fig11(p, report, out, written, paper),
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
    if paper is not None:
        print(f"calibration_plots: paper laws drawn on {', '.join(paper) if paper else 'no figure'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
