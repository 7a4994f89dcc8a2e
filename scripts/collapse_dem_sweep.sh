#!/usr/bin/env bash
# Benchmark sweep of the DEM column collapse (docs/dem_collapse.md, "Benchmark"): runout, repose
# angle, front speed and wall time against column size, slice width, stiffness and fluid.
# Usage: [THREADS=n] scripts/collapse_dem_sweep.sh [BUILD_DIR] [OUT_DIR] [small|default] [CASES]
#   small   (default): the 12 mm column (about 1060 grains per 8 d of width), ~2 min a case
#   default: the 25 mm FAM column of the defaults (about 4 800 grains), ~10 min CPU a case
#   CASES: space-separated case names to run (default: all)
#   THREADS: OpenMP threads per run (default 1: on a loaded 2-core box 2 threads are 20x slower)
#   STRICT_REST: dem_collapse/strict_rest_speed (default 0.1: each run stops at the end of the
#     flow, as the documented table; 0.02 goes on to the strict rest, 3-5x the simulated time)
# Prints a Markdown table (scripts/collapse_dem_table.py); every run keeps its folder.
set -euo pipefail
build=${1:-build}
out=${2:-/tmp/collapse_dem_sweep}
size=${3:-small}
only=${4:-}
threads=${THREADS:-1}
strict_rest=${STRICT_REST:-0.1}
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
  "wet|"
  "dry|--set material/eta_f=0"
  "wet_seed2|--set dem_collapse/seed=2"
  "dry_seed2|--set material/eta_f=0 --set dem_collapse/seed=2"
  "wet_E5e6|--set dem_collapse/youngs_modulus=5e6"
  "wet_E1e6|--set dem_collapse/youngs_modulus=1e6"
  "wet_w12|--set dem_collapse/width=12"
  "wet_safety02|--set dem/time_step_safety=0.2"
)
dirs=()
for c in "${cases[@]}"; do
  name=${c%%|*}
  extra=${c#*|}
  if [ -n "$only" ] && [[ " $only " != *" $name "* ]]; then continue; fi
  # shellcheck disable=SC2086
  nice "$viscol" collapse --model dem --threads "$threads" "${geometry[@]}" $extra --set dem_collapse/vtk_every=0 \
    --set dem_collapse/strict_rest_speed="$strict_rest" \
    --output "$out/$name" > "$out/$name.log" 2>&1 || { echo "$name failed: see $out/$name.log"; continue; }
  dirs+=("$out/$name")
done
python3 "$(dirname "$0")/collapse_dem_table.py" "${dirs[@]}"
echo
echo "uptime: $(uptime)"
