#!/usr/bin/env bash
# Benchmark sweep of the DEM column collapse (docs/dem_collapse.md, "Benchmark"): runout, repose
# angle, front speed and wall time against column size, slice width, stiffness and fluid.
# Usage: scripts/collapse_dem_sweep.sh [BUILD_DIR] [OUT_DIR] [small|default]
#   small   (default): the 12 mm test column (about 1000 grains per 8 d of width), minutes in all
#   default: the 40 mm FAM column of the defaults (about 12 000 grains), hours in all
# Prints a Markdown table; every run keeps its folder (summary.json, surface.csv, particles).
set -euo pipefail
build=${1:-build}
out=${2:-/tmp/collapse_dem_sweep}
size=${3:-small}
viscol="$build/apps/viscol"
[ -x "$viscol" ] || viscol="$build/viscol"
mkdir -p "$out"
if [ "$size" = small ]; then
  geometry=(--set column/length=0.012 --set column/height=0.012 --set column/channel_length=0.05)
else
  geometry=()
fi
# name | extra settings
cases=(
  "wet_E2e6|--set dem_collapse/youngs_modulus=2e6"
  "wet_E5e6|--set dem_collapse/youngs_modulus=5e6"
  "wet_E2e7|--set dem_collapse/youngs_modulus=2e7"
  "dry_E5e6|--set dem_collapse/youngs_modulus=5e6 --set material/eta_f=0"
  "wet_E5e6_w12|--set dem_collapse/youngs_modulus=5e6 --set dem_collapse/width=12"
  "wet_E5e6_seed2|--set dem_collapse/youngs_modulus=5e6 --set dem_collapse/seed=2"
)
echo "| case | grains | kappa | eta_f (Pa s) | runout (m) | (L-L0)/L0 | H_inf (m) | repose (deg) | max front speed (m/s) | t_rest (s) | wall (s) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  name=${c%%|*}
  extra=${c#*|}
  # shellcheck disable=SC2086
  nice "$viscol" collapse --model dem "${geometry[@]}" $extra --set dem_collapse/vtk_every=0 \
    --output "$out/$name" > "$out/$name.log" 2>&1 || { echo "| $name | failed: see $out/$name.log |"; continue; }
  python3 - "$out/$name/summary.json" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r, m = s["results"], s["results"]["metrics"]
p = s["parameters"]
print(f"| {sys.argv[2]} | {r['n_particles']} | {r['kappa']:.0f} | {p['material']['eta_f']} | "
      f"{m['runout_m']:.4f} | {m['relative_runout']:.2f} | {m['final_height_m']:.4f} | "
      f"{m['repose_angle_deg']:.1f} | {r['max_front_speed_m_s']:.3f} | {r['collapse_time_s']:.3f} | "
      f"{r['wall_time']:.0f} |")
PY
done
echo
echo "uptime: $(uptime)"
