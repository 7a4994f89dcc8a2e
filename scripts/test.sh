#!/usr/bin/env bash
# Installs the dependencies (if missing), builds viscol and runs the whole test suite, then the
# input-reader tests (parameter files, JSON, --set, rheology.json, points CSV, particle CSV and
# HDF5 checkpoint fuzzing) again under AddressSanitizer + UBSan.
#   scripts/test.sh            every tier (ctest labels unit, integration, validation)
#   scripts/test.sh --quick    builds, then runs the unit tier only (ctest -L unit)
# SANITIZE=0 skips the sanitizer stage.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
  esac
done
source "$root/scripts/progress.sh"
start=$(date +%s)
bash "$root/scripts/build.sh"
echo "test.sh: built in $(( $(date +%s) - start )) s"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
build="${BUILD_DIR:-$root/build}"
if [ "$quick" = 1 ]; then
  (cd "$build" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 900 -L '^unit$') |
    tee "$build/ctest.log"
  echo "test.sh: unit tests done after $(( $(date +%s) - start )) s"
  grep -E "tests passed, [0-9]+ tests failed out of" "$build/ctest.log" | tail -n 1
  exit 0
fi
(cd "$build" && ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 900) | tee "$build/ctest.log"
summary=$(grep -E "tests passed, [0-9]+ tests failed out of" "$build/ctest.log" | tail -n 1)
echo "test.sh: release tests done after $(( $(date +%s) - start )) s"

if [ "${SANITIZE:-1}" != "0" ]; then
  asan="$root/build-asan"
  targets=(test_coupling test_coupling_collapse test_coupling_rheology test_dem_readers)
  echo "test.sh: sanitizer build of ${targets[*]} in $asan (full logs: $asan.cmake.log, $asan.make.log)" >&2
  cmake -S "$root" -B "$asan" -DCMAKE_BUILD_TYPE=Sanitize -DVISCOL_TESTS_BUILD_BINARY=OFF \
    >"$asan.cmake.log" 2>&1 || { cat "$asan.cmake.log" >&2; exit 1; }
  cmake --build "$asan" -j "${JOBS:-$(nproc)}" --target "${targets[@]}" 2>&1 |
    make_progress "sanitizer build" "$asan.make.log" || { tail -n 60 "$asan.make.log" >&2; exit 1; }
  for t in "${targets[@]}"; do
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      "$asan/tests/$t" --gtest_brief=1
  done
  echo "test.sh: sanitizer tests (${targets[*]}) passed"
fi
echo "test.sh: install, build and tests took $(( $(date +%s) - start )) s"
# ctest's closing line, last (the sanitizer stage above prints its own lines after it).
echo "$summary"
