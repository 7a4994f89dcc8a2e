#!/usr/bin/env bash
# Installs the dependencies (if missing) and builds viscol (Release, -O3) into build/.
# BUILD_TYPE=Debug|Sanitize|Release and BUILD_DIR override the defaults. Prints a line per stage
# and the build's progress on stderr; the full logs are $BUILD_DIR.deps.log (the package
# installation), $BUILD_DIR.cmake.log and $BUILD_DIR.make.log.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$root/scripts/progress.sh"
build="${BUILD_DIR:-$root/build}"
VISCOL_DEPS_LOG="${VISCOL_DEPS_LOG:-$build.deps.log}" bash "$root/scripts/install-deps.sh"
type="${BUILD_TYPE:-Release}"
jobs="${JOBS:-$(nproc)}"
if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q "CMAKE_BUILD_TYPE:STRING=$type\$" "$build/CMakeCache.txt"; then
  echo "configure: $type build in $build (full log: $build.cmake.log)" >&2
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="$type" >"$build.cmake.log" 2>&1 ||
    { cat "$build.cmake.log" >&2; exit 1; }
fi
cmake --build "$build" -j "$jobs" -- --no-print-directory 2>&1 | make_progress build "$build.make.log" ||
  { tail -n 60 "$build.make.log" >&2; echo "build failed (full log: $build.make.log)" >&2; exit 1; }
