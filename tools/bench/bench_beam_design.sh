#!/usr/bin/env bash
# The fourth-order beam's design with its verification (`pdeode design`, the whole process) at
# N = 100, 200, 400 for the appendage and the fluttering beam, min / median / max of REPEAT (5)
# processes each, and each median as a ratio to Example 5.1's design at N = 400 (the paper's rod,
# second order: the reference measured in the same run).
#
#   tools/bench/bench_beam_design.sh [REPEAT] [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
repeat="${1:-5}"
build="${2:-$here/build/release}"
cli="$build/bin/pdeode"
[[ -x "$cli" ]] || { echo "bench_beam_design: no $cli (build the release preset first)" >&2; exit 2; }

# min median max of REPEAT wall times of one command, in seconds.
measure() {
  local times=()
  for ((i = 0; i < repeat; ++i)); do
    local start end
    start=$(date +%s.%N)
    "$@" > /dev/null 2>&1 || { echo "bench_beam_design: failed: $*" >&2; exit 1; }
    end=$(date +%s.%N)
    times+=("$(echo "$end - $start" | bc -l)")
  done
  printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {printf "%.3f %.3f %.3f\n", a[1], a[int((NR+1)/2)], a[NR]}'
}

read -r _ reference _ <<< "$(measure "$cli" design "$here/scenarios/natarajan_ex51.yaml" --set pde.resolution=400 --strict)"
printf '%-22s %6s %28s %10s\n' "scenario" "N" "min / median / max [s]" "/ ex51"
printf '%-22s %6s %28s %10s\n' "natarajan_ex51" 400 "(reference) $reference" "1.00"
for scenario in beam_appendage beam_flutter; do
  for n in 100 200 400; do
    read -r low middle high <<< "$(measure "$cli" design "$here/scenarios/$scenario.yaml" --set pde.resolution=$n --strict)"
    printf '%-22s %6s %28s %10.2f\n' "$scenario" "$n" "$low / $middle / $high" "$(echo "$middle / $reference" | bc -l)"
  done
done
