#!/usr/bin/env bash
# CPU time per step of two froth binaries on the callgrind cases run longer (200 steps), interleaved
# old/new ROUNDS times so that both see the same machine load; prints each run's cpu_seconds per step.
#   bench/pair_pass/timing.sh OLD_FROTH NEW_FROTH [ROUNDS] [STRAIN]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
old=$1 new=$2 rounds=${3:-3} strain=${4:-0.2}
work=$(mktemp -d /tmp/froth-pair-pass-timing.XXXXXX)
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
for case in "$here"/callgrind/*.json; do
  name=$(basename "$case" .json)
  /usr/bin/python3 -c "import json,sys; c=json.load(open(sys.argv[1])); c['run']['strain']=float(sys.argv[2]); json.dump(c, open(sys.argv[3],'w'))" \
    "$case" "$strain" "$work/$name.json"
  for round in $(seq "$rounds"); do
    for which in old new; do
      bin=$old; [ "$which" = new ] && bin=$new
      out="$work/$name-$which-$round"
      OMP_NUM_THREADS=1 "$bin" run "$work/$name.json" --out "$out" -t 1 -q --config-cache "$work/cache"
      /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(sys.argv[2], sys.argv[3], sys.argv[4], '%.6f' % (r['cpu_seconds']/r['steps']))" \
        "$out/result.json" "$name" "$which" "$round"
    done
  done
done
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
rm -rf "$work"
