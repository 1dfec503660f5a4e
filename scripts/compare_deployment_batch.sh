#!/usr/bin/env bash
# Same answers as batch mode? Runs config/ring-fbr-3.json for seeds 1..N
# (default 20) in batch mode and as a DDS deployment at a real-time factor
# (default 20), then prints, side by side per seed, the first meeting and the
# rendezvous; R and mean t with 95% intervals for both modes; the
# paired-bootstrap interval of the ratio of mean t (DDS over batch); and the
# deployment's control-loop stalls. Runs already in OUT are kept. Further
# arguments go to `launch` (e.g. --lockstep).
# Usage: bash scripts/compare_deployment_batch.sh [SEEDS] [RTF] [OUT] [LAUNCH OPTION...]
set -euo pipefail
cd "$(dirname "$0")/.."
seeds="${1:-20}"
rtf="${2:-20}"
out="${3:-out/compare-deployment-rtf$rtf}"
shift $(( $# < 3 ? $# : 3 ))
launch_options=("$@")
mkdir -p "$out"
for seed in $(seq 1 "$seeds"); do
  [ -f "$out/batch/s$seed/result.json" ] ||
    ./build/bin/rendezvous run --quiet --config config/ring-fbr-3.json --set seed=$seed --set write_png=false \
      --out "$out/batch/s$seed" > /dev/null
  [ -f "$out/dds/s$seed/result.json" ] ||
    ./build/bin/rendezvous launch --quiet --config config/ring-fbr-3.json --set seed=$seed --set write_png=false \
      --rtf "$rtf" "${launch_options[@]}" --out "$out/dds/s$seed" > /dev/null
  echo "seed $seed of $seeds done" >&2
done
python3 scripts/compare_runs.py "$out/batch" "$out/dds" "$seeds"
