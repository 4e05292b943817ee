#!/usr/bin/env bash
# Installs every Debian 12 package pdeode needs (build, tests, plots), then configures and builds.
#
#   tools/setup.sh [PRESET]      PRESET is a CMakePresets.json configure preset (default: release)
#
# Runs `apt-get update` once, and only when a package is missing; packages already present are
# skipped. Must run as root (or with sudo available) on a fresh machine.
set -euo pipefail

preset="${1:-release}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev            # linear algebra
  libsundials-dev          # CVODE / ARKODE with KLU (pulls in MPI and PETSc)
  libsuitesparse-dev       # KLU itself (shift-invert spectra of large closed loops)
  libboost-dev             # Boost.DLL (header-only)
  libspdlog-dev libfmt-dev # logging
  libhdf5-dev              # HDF5 C and C++ API, hdf5_hl dimension scales
  zlib1g-dev               # deflate of run-file chunks on a worker thread
  libyaml-cpp-dev          # scenario files
  libcli11-dev             # command line
  libgtest-dev libgmock-dev
  libmuparser-dev          # expressions in scenario files
  nlohmann-json3-dev       # --json output
  libspectra-dev           # sparse eigenvalues
  liblapacke-dev libopenblas0-pthread  # dense eigenvalues (dgeev), OpenBLAS as the LAPACK
  libopenmpi-dev openmpi-bin
  python3 python3-numpy python3-h5py python3-matplotlib
  python3-xarray python3-h5netcdf  # run files opened as xarray Datasets (pdeode.open_run)
  pybind11-dev python3-dev  # the Python module pdeode (python/)
  python3-venv             # venvs to pip-install the module into (ensurepip; tests/python/test_pip_install.py)
  python3-pytest python3-scipy     # its tests, and independent reference computations
  python3-pil              # GIF animations of profiles (tools/plot.py --animate)
  paraview python3-paraview xvfb xauth  # tests: ParaView's own readers open a plate's XDMF (pvbatch)
  python3-meshio           # tests: meshio reads it too
  time                     # GNU time: peak memory in tools/bench
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} Debian packages present"
fi

cd "$here"
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$(nproc)"
