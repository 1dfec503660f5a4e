#!/usr/bin/env bash
# Same answers as batch mode? Runs config/ring-fbr-3.json for seeds 1..N
# (default 10) in batch mode and as a DDS deployment at a real-time factor
# (default 40), then prints R (runs that met) and mean t with 95% intervals
# (Student t over the runs that met) for both.
# Usage: bash scripts/compare_deployment_batch.sh [SEEDS] [RTF]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-10}"
rtf="${2:-40}"
out=out/compare-deployment
mkdir -p "$out"
for seed in $(seq 1 "$seeds"); do
  ./build/bin/rendezvous run --quiet --config config/ring-fbr-3.json --set seed=$seed --set write_png=false \
    --out "$out/batch/s$seed" > /dev/null
  ./build/bin/rendezvous launch --quiet --config config/ring-fbr-3.json --set seed=$seed --set write_png=false \
    --rtf "$rtf" --out "$out/dds/s$seed" > /dev/null
done
python3 - "$out" "$seeds" <<'PY'
import json, math, statistics, sys
from statistics import mean, stdev
out, seeds = sys.argv[1], int(sys.argv[2])
T975 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26, 10: 2.23, 11: 2.20, 12: 2.18, 13: 2.16, 14: 2.14, 15: 2.13, 19: 2.09, 29: 2.05}
print("| mode | R | mean t (s) | 95% CI of mean t | runs |")
print("|---|---|---|---|---|")
for mode in ("batch", "dds"):
    times = []
    for seed in range(1, seeds + 1):
        r = json.load(open(f"{out}/{mode}/s{seed}/result.json"))
        if r["rendezvous"]:
            times.append(r["time_s"])
    m = mean(times) if times else float("nan")
    if len(times) > 1:
        t = T975.get(len(times) - 1, 2.0)
        h = t * stdev(times) / math.sqrt(len(times))
        ci = f"[{m - h:.0f}, {m + h:.0f}]"
    else:
        ci = "-"
    print(f"| {mode} | {len(times) / seeds:.1f} | {m:.0f} | {ci} | {seeds} |")
PY
