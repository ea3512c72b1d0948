#!/usr/bin/env bash
# Builds froth_micro in its own build dir and prints the kernel table for each thread count.
#   bench/micro/run.sh [--threads "1 2"] [--build DIR] [--repetitions R] [--min-time S]
#                      [--time auto|cpu|real] [--filter REGEX]
# JSON results land in DIR/micro-<threads>t-<time>.json (table.py merges several runs: the fastest
# repetition of each benchmark wins); configurations are cached in DIR/micro-configurations.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build-micro"
threads="1 2"
repetitions=5
min_time=0.1
time_basis=auto
tag=$(date -u +%H%M%S)
revision=$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)
filter=.
while [ $# -gt 0 ]; do
    case "$1" in
        --threads) threads="$2"; shift 2 ;;
        --build) build="$2"; shift 2 ;;
        --repetitions) repetitions="$2"; shift 2 ;;
        --min-time) min_time="$2"; shift 2 ;;
        --time) time_basis="$2"; shift 2 ;;
        --filter) filter="$2"; shift 2 ;;
        -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
        *) echo "unknown option $1" >&2; exit 2 ;;
    esac
done

"$here/install.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFROTH_BUILD_BENCH=ON -DFROTH_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target froth_micro -j2

# As the froth CLI since 7b9a5ae: passive OpenMP waits unless the caller chose (libgomp's busy-wait
# default turns a descheduled partner thread into a multi-ms stall on a shared machine).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"
results=()
for t in $threads; do
    out="$build/micro-${t}t-$tag.json"
    echo "== OMP_NUM_THREADS=$t (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
    (cd "$build" && OMP_NUM_THREADS="$t" OMP_PROC_BIND=false ./bench/froth_micro \
        --benchmark_filter="$filter" --benchmark_repetitions="$repetitions" \
        --benchmark_min_time="$min_time" --benchmark_context=omp_threads="$t" \
        --benchmark_context=engine_revision="$revision" \
        --benchmark_out="$out" --benchmark_out_format=json >/dev/null)
    results+=("$out")
done
python3 "$here/table.py" --time "$time_basis" "${results[@]}"
