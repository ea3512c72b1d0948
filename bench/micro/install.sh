#!/usr/bin/env bash
# Installs Debian's Google Benchmark (libbenchmark-dev, which froth_micro links) if CMake cannot
# find it. Nothing but the Debian package is downloaded; scripts/setup.sh does not need it.
set -euo pipefail

have_benchmark() {
    for dir in /usr/lib/*/cmake/benchmark /usr/lib/cmake/benchmark /usr/local/lib/cmake/benchmark \
               /usr/local/lib/*/cmake/benchmark; do
        if [ -f "$dir/benchmarkConfig.cmake" ]; then
            echo "$dir"
            return 0
        fi
    done
    return 1
}

if where=$(have_benchmark); then
    echo "Google Benchmark already installed: $where"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y libbenchmark-dev

where=$(have_benchmark) || { echo "libbenchmark-dev installed but benchmarkConfig.cmake not found" >&2; exit 1; }
echo "Google Benchmark installed: $where"
