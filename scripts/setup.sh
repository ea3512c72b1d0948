#!/usr/bin/env bash
# Installs froth's build and test dependencies from the Debian archive.
# Safe to run repeatedly: it only calls apt-get when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsqlite3-dev sqlite3 nlohmann-json3-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  python3 python3-h5py python3-numpy python3-matplotlib
  # tests/reference/unequal_bubbles.py (regenerates the exact two-sphere table in 32-digit arithmetic)
  python3-mpmath
  # Stock LAMMPS: tests/lammps cross-checks the forces inside the suite, and the output tests read the
  # dump back with it. The output tests open froth's files with the real clients (docs/outputs.md). Installed sizes:
  # python3-mdanalysis 17 MB; lammps with its library and data 66 MB; python3-paraview with
  # paraview 540 MB (plus shared Qt/VTK/MPI libraries): the largest part of a fresh CI setup.
  python3-mdanalysis lammps python3-paraview
  # the Slurm backend's integration tests (tests/slurm, scripts/slurm-local.sh)
  slurmctld slurmd slurm-client munge
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "froth setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
