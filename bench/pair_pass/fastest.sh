#!/usr/bin/env bash
# Fastest CPU (or wall) time per step (ms) of each froth binary on each case, runs interleaved (binary 1, 2, ...,
# then again) ROUNDS times so that all see the same machine load; the strain of each case is set to
# STRAIN. The configuration is built once into a cache shared by all binaries.
#   [THREADS=2] [CLOCK=wall] bench/pair_pass/fastest.sh ROUNDS STRAIN CASE.json ... -- FROTH ...
# THREADS (default 1) is each run's thread count; CLOCK (cpu, the default, or wall) the time reported:
# with threads the wall time is the one that shows a speed-up.
set -euo pipefail
rounds=$1 strain=$2
shift 2
cases=()
while [ "$1" != "--" ]; do cases+=("$1"); shift; done
shift
bins=("$@")
threads=${THREADS:-1} clock=${CLOCK:-cpu}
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
      OMP_NUM_THREADS=$threads "${bins[$k]}" run "$work/$name.json" --out "$out" -t "$threads" -q --config-cache "$work/cache"
      t=$(/usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print('%.4f' % (r[sys.argv[2] + '_seconds']/r['steps']*1000))" "$out/result.json" "$clock")
      if [ -z "${best[$k]:-}" ] || /usr/bin/python3 -c "import sys; sys.exit(not float(sys.argv[1]) < float(sys.argv[2]))" "$t" "${best[$k]}"; then
        best[$k]=$t
      fi
    done
  done
  printf '%-40s' "$name"
  for k in "${!bins[@]}"; do printf ' %10s' "${best[$k]}"; done
  printf '   %s ms/step on %s thread(s), fastest of %s\n' "$clock" "$threads" "$rounds"
done
echo "binaries: ${bins[*]}"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$work"
