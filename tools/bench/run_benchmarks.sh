#!/usr/bin/env bash
# Runs every benchmark and prints its figures. Build first: cmake --build --preset release.
set -euo pipefail
bench="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/release/bench"
echo "== discrete Sylvester solve, N = 1e3 .. 1e5 =="; "$bench/bench_discrete_sylvester"
echo "== Example 5.1 closed loop, t_end = 20 =="; "$bench/bench_closed_loop" 20
echo "== Example 5.1 closed loop, t_end = 200 (memory must stay flat) =="; "$bench/bench_closed_loop" 200
echo "== pdeode against a scipy reference (Examples 5.1, 5.2) =="; /usr/bin/python3 "$(dirname "${BASH_SOURCE[0]}")/bench_vs_scipy.py"
echo "== the heat plate: design at N = 50 .. 300, runs up to 100 =="
PYTHONPATH="$bench/../python" /usr/bin/python3 "$(dirname "${BASH_SOURCE[0]}")/bench_heat_plate.py" --sizes 50,100,200,300 --run-max 100
