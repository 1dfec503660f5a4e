#!/usr/bin/env bash
# Deployment benchmark: 3, 5 and 8 FBR agents on Ring over Cyclone DDS
# (loopback), each for SECONDS simulated seconds (default 300) at each
# requested real-time factor (default: 20 50 100). Prints, per run: requested
# and achieved real-time factor, worst lag, DDS payload bytes per agent per
# simulated second, and link-up-to-agreed-leader times (simulated seconds,
# median and p95), and the agents' control-loop stalls (the worst agent's).
# Usage: bash scripts/bench_deployment.sh [SECONDS] [RTF...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-300}"
shift || true
rtfs=("$@")
[ ${#rtfs[@]} -gt 0 ] || rtfs=(20 50 100)
out=out/bench-deployment
mkdir -p "$out"
for rtf in "${rtfs[@]}"; do
  for robots in 3 5 8; do
    ./build/bin/rendezvous launch --quiet --config config/ring-fbr-3.json --set robots=$robots \
      --set time_limit_s="$seconds" --rtf "$rtf" --out "$out/m$robots-x$rtf" > /dev/null
  done
done
python3 - "$out" "${rtfs[@]}" <<'PY'
import json, statistics, sys
out, rtfs = sys.argv[1], sys.argv[2:]
print("| agents | requested RTF | achieved RTF | max lag (sim s) | bytes/agent/sim-s (median) | link-up to leader, median / p95 (sim s) | meetings | stall p99, worst agent (sim s) | worst stall (sim s) | worst stall while merging (sim s) |")
print("|---|---|---|---|---|---|---|---|---|---|")
for rtf in rtfs:
    for robots in (3, 5, 8):
        r = json.load(open(f"{out}/m{robots}-x{rtf}/result.json"))
        d = r["deployment"]
        rates = [a["bytes_per_sim_s"] for a in d["agents"]]
        agree = sorted(d["leader_agreement_s"])
        if agree:
            p95 = agree[min(len(agree) - 1, int(round(0.95 * (len(agree) - 1))))]
            leader = f"{statistics.median(agree):.1f} / {p95:.1f}"
        else:
            leader = "-"
        stall = lambda key: max(a.get(key, 0.0) for a in d["agents"])
        print(f"| {robots} | {rtf} | {d['achieved_real_time_factor']:.1f} | {d['max_lag_s']:.1f} | "
              f"{statistics.median(rates):.0f} | {leader} | {len(agree)} | {stall('control_stall_p99_s'):.2f} | "
              f"{stall('control_stall_max_s'):.2f} | {stall('control_stall_merging_max_s'):.2f} |")
PY
