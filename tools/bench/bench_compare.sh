#!/usr/bin/env bash
# `pdeode compare` on a scenario (default scenarios/compare_string.yaml): the whole command, the
# command without the overlay plots (--no-plot), and without plots and margins (--no-margin:
# design, verification and runs only, the floor the margin search and the plots add to). Prints
# min / median / max of REPEAT whole processes each, the spectra the margin search computed,
# and each median as a ratio to the floor's.
# Run by hand after a release build:  tools/bench/bench_compare.sh [SCENARIO] [REPEAT] [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
scenario="${1:-$root/scenarios/compare_string.yaml}"
repeat="${2:-5}"
build="${3:-$root/build/release}"
pdeode="$build/bin/pdeode"
[[ -x "$pdeode" ]] || { echo "bench_compare.sh: no $pdeode; build first (cmake --build --preset release)" >&2; exit 2; }
[[ -f "$scenario" ]] || { echo "bench_compare.sh: no scenario $scenario" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/pdeode-bench-compare-XXXXXX")"
trap 'rm -rf "$work"' EXIT

# Seconds of one whole process, from bash's own clock.
seconds() {
  local start end
  start=$(date +%s.%N)
  "$pdeode" compare "$scenario" -o "$work/out" --force "$@" >/dev/null 2>"$work/log" ||
    { echo "bench_compare.sh: pdeode compare $* failed:" >&2; cat "$work/log" >&2; exit 1; }
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.4f\n", b - a}'
}

# "min median max" of REPEAT runs of one variant.
spread() {
  local values=()
  for _ in $(seq "$repeat"); do values+=("$(seconds "$@")"); done
  printf '%s\n' "${values[@]}" | sort -g | awk '{v[NR] = $1} END {printf "%.3f %.3f %.3f\n", v[1], v[int((NR + 1) / 2)], v[NR]}'
}

echo "pdeode compare $(basename "$scenario"), $repeat whole processes each, $(nproc) cores"
floor=$(spread --no-plot --no-margin)
no_plot=$(spread --no-plot)
whole=$(spread)
median() { echo "$1" | awk '{print $2}'; }
evaluations=$(/usr/bin/python3 - "$work/out" <<'PY'
import glob, sys
import h5py
for name in sorted(glob.glob(sys.argv[1] + "/*.h5")):
    with h5py.File(name, "r") as run:
        attrs = run["analysis"].attrs if "analysis" in run else {}
        if "margin_evaluations" in attrs:
            print(f"  {name.rsplit('/', 1)[-1]}: margin {attrs['margin']:.6g} from {attrs['margin_evaluations']} spectra")
PY
)
printf '%-36s %s   (min median max [s])   median / floor\n' "variant" ""
for row in "design, verification, runs (--no-plot --no-margin)|$floor" "with the margins (--no-plot)|$no_plot" "whole command (margins and plots)|$whole"; do
  label="${row%%|*}"
  figures="${row#*|}"
  printf '%-52s %s   %.2f\n' "$label" "$figures" "$(awk -v a="$(median "$figures")" -v b="$(median "$floor")" 'BEGIN {print a / b}')"
done
echo "$evaluations"
