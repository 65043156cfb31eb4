#!/usr/bin/env bash
# Installs granlift's Debian packages (if missing) and builds it in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs=(build-essential cmake libgtest-dev libgmock-dev libbenchmark-dev libtomlplusplus-dev
      libcli11-dev libfmt-dev zlib1g-dev nlohmann-json3-dev libsuitesparse-dev python3 python3-numpy
      python3-matplotlib openmpi-bin libopenmpi-dev
      python3-vtk9 lammps liggghts
      # the python module (import granlift), its tests and the notebook
      pybind11-dev python3-dev python3-pytest python3-pandas jupyter-nbconvert python3-ipykernel
      python3-nbclient)
# The one-node Slurm test (GRANLIFT_SLURM_TEST=1, docs/cluster.md) needs Slurm and munge.
if [ "${GRANLIFT_SLURM_TEST:-0}" = 1 ]; then pkgs+=(slurm-wlm munge); fi
missing=()
for p in "${pkgs[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
# Debian's python3 (with its numpy) for the module, not a pyenv one on PATH.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 ${GRANLIFT_CMAKE_ARGS:-}
cmake --build build -j"$(nproc)"
