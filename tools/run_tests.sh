#!/usr/bin/env bash
# Quick start (2): install what is missing, build, and run the whole test suite through ctest.
#
#   tools/run_tests.sh            release build + tests, then the AddressSanitizer/UBSan build + tests
#   tools/run_tests.sh --no-asan  release only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

asan=1
for arg in "$@"; do
  case "$arg" in
    --no-asan) asan=0 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "run_tests.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

tools/setup.sh release
status=0
if ((asan)); then
  echo "== release suite =="
  ctest --preset release -j "$(nproc)" || status=$?
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer suite =="
  cmake --preset asan
  cmake --build --preset asan -j "$(nproc)"
  ctest --preset asan -j "$(nproc)" || status=$?
else
  ctest --preset release -j "$(nproc)" || status=$?
fi
exit "$status"
