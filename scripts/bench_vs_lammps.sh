#!/usr/bin/env bash
# viscol against LAMMPS on one packing, side by side in one run (docs/dem.md, "Against LAMMPS").
#
#   scripts/bench_vs_lammps.sh [--viscol BIN]... [--steps N] [--threads 1,2] [--repeats R]
#                              [--bed bed.csv --lateral L] [--output DIR]
#
# The packing is the reference bed of `viscol bench` (6400 grains, d U[2, 3] mm, E 29 GPa,
# nu 0.2, e 0.2, mu_p 0.1, 50 g, between flat walls normal to z, periodic in x and y), prepared
# once by the first binary (or read from --bed) and read by both codes: viscol with
# bench/initial_csv, LAMMPS (Debian's `lammps`, /usr/bin/lmp) with read_data, pair_style
# granular hertz/material + tangential mindlin + damping tsuji, fix wall/gran on the two walls,
# the same dt and skin, MPI ranks for its parallel runs. Each repeat times every code at every
# thread (rank) count one after the other, so that the codes see the same load; the table gives
# the median of the repeats. More than one --viscol compares binaries (old against new) in the
# same rounds. Optional: without lmp the LAMMPS rows are skipped.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bins=() steps=20000 threads=1,2 repeats=3 bed="" lateral="" out=""
while (($#)); do
  case "$1" in
    --viscol) bins+=("$2"); shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --bed) bed="$2"; shift 2 ;;
    --lateral) lateral="$2"; shift 2 ;;
    --output) out="$2"; shift 2 ;;
    -h|--help) sed -n 2,16p "$0"; exit 0 ;;
    *) echo "bench_vs_lammps.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
((${#bins[@]})) || bins=("${BUILD_DIR:-$root/build}/apps/viscol")
for b in "${bins[@]}"; do
  [[ -x "$b" ]] || { echo "bench_vs_lammps.sh: --viscol '$b' is not an executable" >&2; exit 2; }
done
[[ "$steps" =~ ^[0-9]+$ ]] && ((steps > 0)) || { echo "bench_vs_lammps.sh: --steps must be a positive integer" >&2; exit 2; }
[[ "$repeats" =~ ^[0-9]+$ ]] && ((repeats > 0)) || { echo "bench_vs_lammps.sh: --repeats must be a positive integer" >&2; exit 2; }
[[ "$threads" =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "bench_vs_lammps.sh: --threads must be a list like 1,2" >&2; exit 2; }
out="${out:-$(mktemp -d /tmp/viscol-vs-lammps.XXXXXX)}"
mkdir -p "$out"
lmp_bin="$(command -v lmp || true)"
[[ -n "$lmp_bin" ]] || echo "bench_vs_lammps.sh: lmp not found (apt-get install lammps): viscol rows only" >&2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# 1. The packing.
if [[ -z "$bed" ]]; then
  echo "preparing the reference bed (${bins[0]} bench, ~30 s)" >&2
  "${bins[0]}" bench --target dem --set bench/steps=1 --set bench/threads=1 \
    --set bench/configurations=dry --output "$out/prepare" >"$out/prepare.log" 2>&1
  bed="$out/prepare/bed.csv"
  lateral="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["results"]["scene"]["lateral_size_m"])' "$out/prepare/summary.json")"
fi
[[ -f "$bed" && -n "$lateral" ]] || { echo "bench_vs_lammps.sh: --bed needs --lateral (the periodic box, m)" >&2; exit 2; }

# 2. The same packing as a LAMMPS data file: the box starts where viscol's does (lowest
# x - r, y - r, z - r), the walls are viscol's (bottom at the lowest z - r, top 0.05 d_mean
# above the highest z + r).
python3 - "$bed" "$lateral" "$out" <<'EOF'
import sys
bed, L, out = sys.argv[1], float(sys.argv[2]), sys.argv[3]
rows = [list(map(float, l.split(","))) for l in open(bed).read().split("\n")[1:] if l.strip()]
lo = [min(r[k] - r[3] for r in rows) for k in range(3)]
hi_z = max(r[2] + r[3] for r in rows)
r_max = max(r[3] for r in rows)
top = hi_z + 0.05 * 2.5e-3
with open(f"{out}/bed.data", "w") as f:
    f.write("viscol reference bed\n\n%d atoms\n1 atom types\n\n" % len(rows))
    f.write("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms # sphere\n\n"
            % (lo[0], lo[0] + L, lo[1], lo[1] + L, lo[2], hi_z + 2 * r_max))
    for i, r in enumerate(rows):
        f.write("%d 1 %.17g 2650 %.17g %.17g %.17g\n" % (i + 1, 2 * r[3], r[0], r[1], r[2]))
with open(f"{out}/walls.txt", "w") as f:
    f.write("%.17g %.17g\n" % (lo[2], top))
EOF
read -r zlo ztop <"$out/walls.txt"
cat >"$out/in.bed" <<EOF
# The viscol reference bed (scripts/bench_vs_lammps.sh): Hertz-Mindlin, Tsuji damping, e 0.2.
units si
atom_style sphere
boundary p p f
newton off
comm_modify vel yes
read_data $out/bed.data
pair_style granular
pair_coeff * * hertz/material 29e9 0.2 0.2 tangential mindlin NULL 1.0 0.1 damping tsuji
fix walls all wall/gran granular hertz/material 29e9 0.2 0.2 tangential mindlin NULL 1.0 0.1 damping tsuji zplane $zlo $ztop
neighbor 2e-4 bin
neigh_modify delay 0 every 1 check yes
fix g all gravity 490.5 vector 0 0 -1
fix integrate all nve/sphere
timestep 2e-7
thermo_style custom step ke
thermo 0
run 200
run $steps
EOF

# 3. Rounds: every code at every count, one after the other, R times.
results="$out/results.txt"
: >"$results"
IFS=, read -r -a counts <<<"$threads"
for ((r = 1; r <= repeats; r++)); do
  for n in "${counts[@]}"; do
    for k in "${!bins[@]}"; do
      d="$out/viscol$k-t$n-r$r"
      "${bins[$k]}" bench --target dem --set bench/initial_csv="$bed" --set bench/lateral_size="$lateral" \
        --set bench/steps="$steps" --set bench/threads="$n" --set bench/configurations=dry \
        --output "$d" >"$d.log" 2>&1
      rate="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["results"]["configurations"][0]["particle_steps_per_second"])' "$d/summary.json")"
      echo "viscol$k $n $r $rate" >>"$results"
      echo "round $r: viscol$k ($n threads) $rate particle-steps/s" >&2
    done
    if [[ -n "$lmp_bin" ]]; then
      log="$out/lammps-n$n-r$r.log"
      if ((n == 1)); then
        "$lmp_bin" -in "$out/in.bed" -log none -screen "$log" >/dev/null
      else
        mpirun -np "$n" --bind-to none "$lmp_bin" -in "$out/in.bed" -log none -screen "$log" >/dev/null
      fi
      rate="$(awk -v s="$steps" '/^Loop time of/ {t = $4; a = $(NF-1)} END {print a * s / t}' "$log")"
      echo "lammps $n $r $rate" >>"$results"
      echo "round $r: LAMMPS ($n ranks) $rate particle-steps/s" >&2
    fi
  done
done

# 4. The table: medians over the rounds, each viscol binary against LAMMPS.
python3 - "$results" "$threads" "${bins[@]}" <<'EOF' | tee "$out/table.md"
import sys, statistics, subprocess, platform
res, counts, bins = sys.argv[1], [int(c) for c in sys.argv[2].split(",")], sys.argv[3:]
rates = {}
for line in open(res):
    code, n, r, v = line.split()
    rates.setdefault((code, int(n)), []).append(float(v))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), platform.processor())
print(f"Host: {cpu}, {len(open('/proc/cpuinfo').read().split('processor')) - 1} CPUs. "
      f"Particle-steps per second, median of {len(next(iter(rates.values())))} rounds (range).\n")
head = "| code | " + " | ".join(f"{n} thread(s)/rank(s)" for n in counts) + " |"
print(head)
print("|---" * (len(counts) + 1) + "|")
def cell(key):
    v = rates.get(key)
    return "-" if not v else f"{statistics.median(v):.3g} ({min(v):.3g}-{max(v):.3g})"
names = [f"viscol{k}" for k in range(len(bins))]
for k, name in enumerate(names):
    print(f"| viscol `{bins[k]}` | " + " | ".join(cell((name, n)) for n in counts) + " |")
if any(k[0] == "lammps" for k in rates):
    print("| LAMMPS (lmp, MPI ranks) | " + " | ".join(cell(("lammps", n)) for n in counts) + " |")
    for k, name in enumerate(names):
        ratios = []
        for n in counts:
            a, b = rates.get((name, n)), rates.get(("lammps", n))
            ratios.append("-" if not a or not b else f"**{statistics.median(a) / statistics.median(b):.2f}x**")
        print(f"| ratio viscol{k} / LAMMPS | " + " | ".join(ratios) + " |")
EOF
echo "outputs: $out" >&2
