#!/usr/bin/env bash
# Fastest CPU time per step (ms) of each froth binary on each case, runs interleaved (binary 1, 2, ...,
# then again) ROUNDS times so that all see the same machine load; the strain of each case is set to
# STRAIN. The configuration is built once into a cache shared by all binaries.
#   bench/pair_pass/fastest.sh ROUNDS STRAIN CASE.json ... -- FROTH ...
set -euo pipefail
rounds=$1 strain=$2
shift 2
cases=()
while [ "$1" != "--" ]; do cases+=("$1"); shift; done
shift
bins=("$@")
work=$(mktemp -d /tmp/froth-fastest.XXXXXX)
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
for case in "${cases[@]}"; do
  name=$(basename "$case" .json)
  /usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1])); c['run']['strain']=float(sys.argv[2]); c['run']['steady_from']=0.2*float(sys.argv[2]); c['run'].pop('block_strain', None); json.dump(c, open(sys.argv[3],'w'))" \
    "$case" "$strain" "$work/$name.json"
  best=()
  for round in $(seq "$rounds"); do
    for k in "${!bins[@]}"; do
      out="$work/$name-$k-$round"
      OMP_NUM_THREADS=1 "${bins[$k]}" run "$work/$name.json" --out "$out" -t 1 -q --config-cache "$work/cache"
      t=$(/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print('%.4f' % (r['cpu_seconds']/r['steps']*1000))" "$out/result.json")
      if [ -z "${best[$k]:-}" ] || /usr/bin/python3 -c "import sys; sys.exit(not float(sys.argv[1]) < float(sys.argv[2]))" "$t" "${best[$k]}"; then
        best[$k]=$t
      fi
    done
  done
  printf '%-40s' "$name"
  for k in "${!bins[@]}"; do printf ' %10s' "${best[$k]}"; done
  printf '   ms/step, fastest of %s\n' "$rounds"
done
echo "binaries: ${bins[*]}"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$work"
