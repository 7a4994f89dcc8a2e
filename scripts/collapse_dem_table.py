#!/usr/bin/env python3
"""Markdown table of DEM collapse runs (docs/dem_collapse.md, "Benchmark").

Usage: scripts/collapse_dem_table.py RUN_DIR...   (each holding a summary.json)
t_90: time for the front to cover 90 % of its final advance L_inf - L0 (from x_f(t), sampled at
dem_collapse/output_interval); mean front speed = 0.9 (L_inf - L0) / t_90.
"""
import json
import os
import sys

print("| case | grains | kappa | eta_f (Pa s) | runout (m) | (L-L0)/L0 | H_inf (m) | repose (deg) "
      "| t_90 (s) | mean front speed (m/s) | at rest | t_rest (s) | steps | wall (s) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    s = json.load(open(os.path.join(d, "summary.json")))
    r, m, p = s["results"], s["results"]["metrics"], s["parameters"]
    t, xf = m["front"]["time_s"], m["front"]["x_f_m"]
    advance = m["runout_m"] - xf[0]
    t90 = next((ti for ti, x in zip(t, xf) if x - xf[0] >= 0.9 * advance), float("nan"))
    speed = 0.9 * advance / t90 if t90 == t90 and t90 > 0 else float("nan")
    print(f"| {os.path.basename(d.rstrip('/'))} | {r['n_particles']} | {r['kappa']:.0f} | "
          f"{p['material']['eta_f']} | {m['runout_m']:.4f} | {m['relative_runout']:.2f} | "
          f"{m['final_height_m']:.4f} | {m['repose_angle_deg']:.1f} | {t90:.2f} | {speed:.3f} | "
          f"{r['at_rest']} | {r['collapse_time_s']:.2f} | {r['deposition_steps'] + r['collapse_steps']} | "
          f"{r['wall_time']:.0f} |")
