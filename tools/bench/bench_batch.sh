#!/usr/bin/env bash
# Throughput of `pdeode batch`: a 100-run sweep (Example 5.1 at N = 1000, t_end = 100, over a
# 10 x 10 grid of the simulated rod's diffusivity and generator perturbation) at -j 1, at -j 2
# and under mpirun -n 2. Prints runs/s and the speed-ups over -j 1, and checks that the three summaries agree.
# Run by hand after a release build:  tools/bench/bench_batch.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build/release}"
pdeode="$build/bin/pdeode"
[[ -x "$pdeode" ]] || { echo "bench_batch.sh: no $pdeode; build first (cmake --build --preset release)" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/pdeode-bench-batch-XXXXXX")"
trap 'rm -rf "$work"' EXIT

# The scenario: Example 5.1 with a sweep section appended, the rod finer and the horizon longer so
# that one run takes about half a second: long enough that the one-off cost of starting MPI
# (seconds in a container) does not dominate, short enough for a 100-run benchmark.
scenario="$work/bench_sweep.yaml"
sed -e 's/^  resolution: 200/  resolution: 1000/' -e 's/^  t_end: 20/  t_end: 100/' -e 's/^  dt_output: 0.05/  dt_output: 0.1/' \
  "$root/scenarios/natarajan_ex51.yaml" > "$scenario"
cat >> "$scenario" <<'YAML'

sweep:
  mode: grid
  values:
    perturb.parameters.a: {from: 0.9, to: 1.35, count: 10}
    perturb.generator_scale: {from: 0, to: 0.18, count: 10}
YAML

# As root (containers), Open MPI refuses to start without being told twice.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

seconds() { date +%s.%N; }
declare -A elapsed
run_case() {  # name, command...
  local name="$1"; shift
  local start end
  start=$(seconds)
  "$@" > "$work/$name.out" 2> "$work/$name.err" || { echo "bench_batch.sh: $name failed:" >&2; cat "$work/$name.err" >&2; exit 1; }
  end=$(seconds)
  elapsed[$name]=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')
  # A case writes 1.7 GB of run files. Left in the page cache, they would be written back to
  # disk while the next case runs, taking a core from it: keep the summary, drop the runs and
  # wait for the disk before the next case.
  cp "$work/$name/summary.csv" "$work/$name.summary.csv"
  rm -rf "${work:?}/$name"
  sync
}

echo "100-run sweep of Example 5.1 (N = 1000, t_end = 100), $(nproc) cores"
run_case j1 "$pdeode" batch "$scenario" -j 1 -o "$work/j1"
run_case j2 "$pdeode" batch "$scenario" -j 2 -o "$work/j2"
if command -v mpirun > /dev/null; then
  run_case mpi2 mpirun --oversubscribe -n 2 "$pdeode" batch "$scenario" -o "$work/mpi2"
else
  echo "(mpirun not found: no MPI figure)"
fi

printf "%-16s %10s %10s %10s\n" "case" "seconds" "runs/s" "speed-up"
for name in j1 j2 mpi2; do
  [[ -n "${elapsed[$name]:-}" ]] || continue
  label="-j 1"; [[ $name == j2 ]] && label="-j 2"; [[ $name == mpi2 ]] && label="mpirun -n 2"
  awk -v n="$label" -v t="${elapsed[$name]}" -v t1="${elapsed[j1]}" \
    'BEGIN { printf "%-16s %10.2f %10.2f %9.2fx\n", n, t, 100 / t, t1 / t }'
done

# The runs are deterministic: every summary must be the same table.
for name in j2 mpi2; do
  [[ -f "$work/$name.summary.csv" ]] || continue
  if cmp -s "$work/j1.summary.csv" "$work/$name.summary.csv"; then
    echo "summary of $name: identical to -j 1"
  else
    echo "summary of $name: DIFFERS from -j 1" >&2; exit 1
  fi
done
grep -c ',complete,' "$work/j1.summary.csv" | awk '{ print "complete runs: " $1 " of 100" }'
