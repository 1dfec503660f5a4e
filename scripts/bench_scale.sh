#!/usr/bin/env bash
# Scale benchmark: FBR teams of 3, 8, 16, 32 and 64 robots on Campus-1 and on
# the largest of the authors' buildings (their Ring), SECONDS simulated
# seconds each (default 600), seed 3, random starts at least 2 m apart
# (line of sight allowed: 64 robots do not fit out of each other's sight).
# Prints, per run: wall time, wall milliseconds per robot-second (simulated),
# peak memory (maximum resident set, /usr/bin/time) and MB per robot, and
# the ratio of the cost per robot-second to that at 8 robots.
# Usage: bash scripts/bench_scale.sh [SECONDS] [BINARY] [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
binary="${2:-./build/bin/rendezvous}"
out="${3:-out/bench-scale}"
mkdir -p "$out"
rows=()
for map in campus-1 authors-ring; do
  for robots in 3 8 16 32 64; do
    dir="$out/$map-m$robots"
    /usr/bin/time -f "%e %M" -o "$dir.time" "$binary" run --quiet --config config/ring-fbr-3.json \
      --set map=$map --set robots=$robots --set seed=3 --set time_limit_s="$seconds" --set write_png=false \
      --set starts.min_separation_m=2 --set starts.out_of_sight=false --out "$dir" > /dev/null
    echo "$map m=$robots: $(cat "$dir.time")" >&2
  done
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
print("| map | robots | simulated s | wall s | wall ms per robot-second | ratio to 8 robots | peak memory (MB) | MB per robot |")
print("|---|---|---|---|---|---|---|---|")
for map_name in ("campus-1", "authors-ring"):
    base = None
    for robots in (3, 8, 16, 32, 64):
        d = f"{out}/{map_name}-m{robots}"
        wall, rss_kb = open(d + ".time").read().split()
        r = json.load(open(d + "/result.json"))
        per = float(wall) * 1000 / (robots * r["sim_time_s"])
        if robots == 8:
            base = per
        ratio = f"{per / base:.2f}" if base else "-"
        mb = int(rss_kb) / 1024
        print(f"| {map_name} | {robots} | {r['sim_time_s']:.0f} | {float(wall):.1f} | {per:.2f} | {ratio} | {mb:.0f} | {mb / robots:.0f} |")
PY
