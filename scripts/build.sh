#!/usr/bin/env bash
# Installs the dependencies (if missing) and builds viscol (Release, -O3) into build/.
# BUILD_TYPE=Debug|Sanitize|Release and BUILD_DIR override the defaults.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
build="${BUILD_DIR:-$root/build}"
type="${BUILD_TYPE:-Release}"
jobs="${JOBS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q "CMAKE_BUILD_TYPE:STRING=$type\$" "$build/CMakeCache.txt"; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="$type" >"$build.cmake.log" 2>&1 ||
    { cat "$build.cmake.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$jobs" -- --no-print-directory >"$build.make.log" 2>&1 ||
  { tail -n 60 "$build.make.log" >&2; echo "build failed (full log: $build.make.log)" >&2; exit 1; }
