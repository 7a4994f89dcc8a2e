#!/usr/bin/env bash
# Installs what viscol needs from Debian 12 packages. Idempotent: does nothing (in about a
# second) when everything is there. Runs apt-get as root, or through sudo.
set -euo pipefail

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
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
