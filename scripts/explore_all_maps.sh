#!/usr/bin/env bash
# One robot explores every shipped map with its config (FBE) for the given
# seeds; prints a Markdown table of the results. Usage: explore_all_maps.sh [SEED...]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| map | seed | end | sim time (s) | coverage | of explorable | distance (m) | wall (s) |"
echo "|---|---|---|---|---|---|---|---|"
for map in ring office campus-1 campus-2 intel; do
  for seed in "${seeds[@]}"; do
    ./build/bin/rendezvous run --config "config/$map.json" --set "seed=$seed" --out "$out/$map-$seed" --quiet >/dev/null
    python3 - "$out/$map-$seed/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"| {r['map']} | {r['seed']} | {r['end_reason']} | {r['sim_time_s']:.0f} | {100*r['coverage']:.1f}% "
      f"| {100*r['explorable_coverage']:.1f}% | {r['robot_results'][0]['distance_m']:.0f} | {r['wall_time_s']:.2f} |")
PY
  done
done
