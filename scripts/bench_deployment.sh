#!/usr/bin/env bash
# Deployment benchmark: 3, 5 and 8 FBR agents on Ring over Cyclone DDS
# (loopback), each for 300 simulated seconds at a requested real-time factor
# (default 20). Prints, per team size: requested and achieved real-time
# factor, worst lag, DDS payload bytes per agent per simulated second, and
# link-up-to-agreed-leader times (simulated seconds, median and p95).
# Usage: bash scripts/bench_deployment.sh [RTF] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
rtf="${1:-20}"
seconds="${2:-300}"
out=out/bench-deployment
mkdir -p "$out"
for robots in 3 5 8; do
  ./build/bin/rendezvous launch --quiet --config config/ring-fbr-3.json --set robots=$robots \
    --set time_limit_s=$seconds --rtf "$rtf" --out "$out/m$robots" > /dev/null
done
python3 - "$out" "$rtf" <<'PY'
import json, statistics, sys
out, rtf = sys.argv[1], float(sys.argv[2])
print("| agents | requested RTF | achieved RTF | max lag (sim s) | bytes/agent/sim-s (median) | link-up to leader, median / p95 (sim s) | meetings |")
print("|---|---|---|---|---|---|---|")
for robots in (3, 5, 8):
    r = json.load(open(f"{out}/m{robots}/result.json"))
    d = r["deployment"]
    rates = [a["bytes_per_sim_s"] for a in d["agents"]]
    agree = sorted(d["leader_agreement_s"])
    p95 = agree[min(len(agree) - 1, int(round(0.95 * (len(agree) - 1))))] if agree else float("nan")
    med = statistics.median(agree) if agree else float("nan")
    print(f"| {robots} | {rtf:.0f} | {d['achieved_real_time_factor']:.1f} | {d['max_lag_s']:.1f} | "
          f"{statistics.median(rates):.0f} | {med:.1f} / {p95:.1f} | {len(agree)} |")
PY
