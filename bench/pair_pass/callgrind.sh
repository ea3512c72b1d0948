#!/usr/bin/env bash
# Callgrind instruction counts of Dynamics::step (the stepping only: configuration building and
# output are outside the toggle) for each case of bench/pair_pass/callgrind, old binary vs new, one
# thread. Repeatable under load, unlike times. Cases are 20 steps at N 1000; the configuration is
# built once into a cache shared by both binaries.
#   bench/pair_pass/callgrind.sh OLD_FROTH NEW_FROTH [CASE_NAME ...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
old=$1 new=$2
shift 2
work=$(mktemp -d /tmp/froth-pair-pass-callgrind.XXXXXX)
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for case in "$here"/callgrind/*.json; do names+=("$(basename "$case" .json)"); done
fi
printf '%-28s %15s %15s %8s\n' case old new new/old
for name in "${names[@]}"; do
  case="$here/callgrind/$name.json"
  "$new" run "$case" --out "$work/warm-$name" -t 1 -q --config-cache "$work/cache"
  counts=()
  for bin in "$old" "$new"; do
    out="$work/run-$name-$RANDOM"
    # OMP_WAIT_POLICY set: the CLI would otherwise re-exec itself, which valgrind cannot follow.
    OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$out.cg" \
      --toggle-collect='froth::Dynamics::step*' "$bin" run "$case" --out "$out" -t 1 -q \
      --config-cache "$work/cache" 2> "$out.log"
    counts+=("$(sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$out.log")")
  done
  printf '%-28s %15s %15s %8.4f\n' "$name" "${counts[0]}" "${counts[1]}" "$(echo "${counts[1]} / ${counts[0]}" | bc -l)"
done
rm -rf "$work"
