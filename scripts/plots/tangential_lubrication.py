#!/usr/bin/env python3
"""The tangential lubrication coefficient of Eq. 2.2b against the gap, in the readings of
docs/paper_reproduction.md, for two equal grains of the paper's mean diameter (2.5 mm), over
gap_min = <d>/10 .. gap_max = <d>, in units of 6 pi eta_f R_eff.

usage: /usr/bin/python3 tangential_lubrication.py OUT.png
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

d = 2.5e-3
R = d / 2
R_eff = R / 2
gap_min, gap_max = d / 10, d
V = (gap_max / 1.25) ** 3  # Eq. 2.3 with theta_c = 0.5


def G_f(g):  # Eq. 2.3
    return 1 - 1 / np.sqrt(1 + V / (math.pi * R_eff * g * g))


g = np.linspace(0, gap_max, 400)
gc = np.maximum(g, gap_min)
paper = np.maximum(8 / 15 * np.log(R_eff / gc) + 0.9588, 0)  # Eq. 2.2b
two_spheres = (R / 6) / R_eff * np.maximum(np.log(R / gc), 0)  # Jeffrey & Onishi, a = b = R
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(g / d, paper, label="Eq. 2.2b as printed (default)")
ax.plot(g / d, paper * G_f(gc) ** 2, label="Eq. 2.2b x G_f^2 (tangential_G_f)")
ax.plot(g / d, two_spheres, label="two spheres (tangential_form = sphere_sphere)")
ax.plot(g / d, G_f(gc) ** 2 * R_eff / gc, "k:", label="normal, Eq. 2.2a: G_f^2 R_eff / gap")
ax.set_xlabel("surface gap / <d>")
ax.set_ylabel("coefficient / (6 pi eta_f R_eff)")
ax.set_ylim(0, 3)
ax.set_xlim(0, 1.05)
ax.axvline(gap_min / d, color="0.7", lw=0.8)
ax.axvline(gap_max / d, color="0.7", lw=0.8)
ax.legend(fontsize=8)
ax.set_title("Two 2.5 mm grains; every form is zero beyond gap_max", fontsize=10)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=110)
