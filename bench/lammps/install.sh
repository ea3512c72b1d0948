#!/usr/bin/env bash
# Installs Debian's stock LAMMPS (the cross-check reference) if no LAMMPS binary is on PATH.
# Nothing but the Debian package is downloaded.
set -euo pipefail

find_lammps() {
    for name in lmp lmp_serial lmp_stable lammps; do
        if command -v "$name" >/dev/null 2>&1; then
            command -v "$name"
            return 0
        fi
    done
    return 1
}

if binary=$(find_lammps); then
    echo "LAMMPS already installed: $binary"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y lammps

binary=$(find_lammps) || { echo "lammps installed but no binary found on PATH" >&2; exit 1; }
echo "LAMMPS installed: $binary"
