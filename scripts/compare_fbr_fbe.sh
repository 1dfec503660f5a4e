#!/usr/bin/env bash
# FBR against FBE on one map for a team, paired by seed (same starts), until
# the campaign runner exists. Usage: compare_fbr_fbe.sh MAP ROBOTS SEED...
set -euo pipefail
cd "$(dirname "$0")/.."
map=$1 robots=$2
shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| seed | FBR end | FBR t (s) | FBE end | FBE t (s) | t_oracle (s) |"
echo "|---|---|---|---|---|---|"
for seed in "$@"; do
  for method in fbr fbe; do
    ./build/bin/rendezvous run --config "config/$map.json" --set "robots=$robots" --set "method=$method" \
      --set "seed=$seed" --set write_png=false --out "$out/$method-$seed" --quiet >/dev/null
  done
  python3 - "$out/fbr-$seed/result.json" "$out/fbe-$seed/result.json" "$seed" <<'PY'
import json, sys
fbr, fbe = (json.load(open(path)) for path in sys.argv[1:3])
show = lambda r: f"{r['time_s']:.1f}" if r['time_s'] is not None else "-"
print(f"| {sys.argv[3]} | {fbr['end_reason']} | {show(fbr)} | {fbe['end_reason']} | {show(fbe)} | {fbr['oracle_time_s']:.1f} |")
PY
done
