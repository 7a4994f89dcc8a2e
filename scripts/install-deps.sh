#!/usr/bin/env bash
# Installs what viscol needs from Debian 12 packages. Idempotent: does nothing (in about a
# second) when everything is there. Runs apt-get as root, or through sudo. Prints a line per
# stage and per 10 % of the download and the installation; apt-get's own output goes to
# VISCOL_DEPS_LOG (default: $TMPDIR/viscol-install-deps.log).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/progress.sh"

PACKAGES=(
  cmake g++ make git ca-certificates
  libdeal.ii-dev        # deal.II 9.4 with MPI, p4est, Trilinos, PETSc (continuum solvers)
  libhdf5-openmpi-dev   # the one HDF5: the OpenMPI build that deal.II links
  libeigen3-dev         # DEM vectors, least squares
  libvtk9-dev           # VTK XML output (particles, force network)
  libgtest-dev          # tests
  nlohmann-json3-dev    # summary.json, rheology.json, JSON parameter files
  libcli11-dev          # command-line parsing
  python3-matplotlib    # PNG plots of calibration and comparison data
  python3-numpy         #   (used by the plotting scripts)
  openmpi-bin           # mpirun for parallel sweeps and continuum runs
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "install-deps: missing packages (${missing[*]}) and not root; run as root or install sudo" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}"
log="${VISCOL_DEPS_LOG:-${TMPDIR:-/tmp}/viscol-install-deps.log}"
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: updating the package lists (full log: $log)" >&2
$SUDO apt-get update -qq >"$log" 2>&1 ||
  { rc=$?; tail -n 30 "$log" >&2; echo "install-deps: apt-get update failed (full log: $log)" >&2; exit $rc; }
echo "install-deps: downloading and installing ${#missing[@]} packages with their dependencies" >&2
$SUDO apt-get install -y -qq --no-install-recommends -o APT::Status-Fd=1 "${missing[@]}" 2>>"$log" |
  apt_progress install-deps "$log" ||
  { rc=$?; tail -n 30 "$log" >&2; echo "install-deps: apt-get install failed (full log: $log)" >&2; exit $rc; }
echo "install-deps: done"
