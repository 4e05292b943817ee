#!/usr/bin/env bash
# Quick start (1): install what is missing, build, and run the main job on the default scenario,
# the paper's Example 5.1 (output feedback through a heat-rod actuator): design, closed-loop
# simulation, HDF5 file and plot in out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tools/setup.sh release
pdeode=build/release/bin/pdeode
mkdir -p out
"$pdeode" run scenarios/natarajan_ex51.yaml -o out/natarajan_ex51.h5 --force
/usr/bin/python3 tools/plot.py out/natarajan_ex51.h5 -o out/natarajan_ex51.png
