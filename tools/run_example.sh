#!/usr/bin/env bash
# Quick start (1): install what is missing, build, and run the main job on the default scenario
# (the paper's Example 5.1). Output goes to out/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
tools/setup.sh release
pdeode=build/release/bin/pdeode
mkdir -p out
"$pdeode" plugins --verbose
