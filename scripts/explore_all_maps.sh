#!/usr/bin/env bash
# One FBE robot with the default settings (no config file) on every shipped
# map, for the given seeds, with and without taking short frontiers before
# finishing (exploration.short_frontiers_before_finishing): how much of the
# explorable area it sees and when the run ends. Prints a Markdown table.
# Usage: bash scripts/explore_all_maps.sh [SEED...]   (default: seed 1)
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
maps=(ring office intel campus-1 campus-2 authors-ring authors-office authors-intel authors-campus-1 authors-campus-2)
for map in "${maps[@]}"; do
  for seed in "${seeds[@]}"; do
    for short in false true; do echo "$map $seed $short"; done
  done
done | xargs -P 2 -L 1 bash -c './build/bin/rendezvous run --quiet --threads 1 --out "'"$out"'/$0-$1-$2" \
  --set map="$0" --set seed="$1" --set write_png=false --set exploration.short_frontiers_before_finishing="$2" >/dev/null'
python3 - "$out" "${#seeds[@]}" "${maps[@]}" "${seeds[@]}" <<'PY'
import json, sys
out, count = sys.argv[1], int(sys.argv[2])
maps, seeds = sys.argv[3:-count], sys.argv[-count:]
print("| map | seed | without short frontiers: explorable seen | ends at (s) | with them: explorable seen | ends at (s) | short ones from (s) | unknown space from (s) |")
print("|---|---|---|---|---|---|---|---|")
for name in maps:
    for seed in seeds:
        row = [name, seed]
        for short in ("false", "true"):
            r = json.load(open(f"{out}/{name}-{seed}-{short}/result.json"))
            end = "" if r["end_reason"] == "exploration_complete" else f" ({r['end_reason']})"
            row += [f"{r['explorable_coverage']:.3f}", f"{r['sim_time_s']:.0f}{end}"]
        for key in ("short_frontiers_since_s", "unknown_space_since_s"):
            since = r["robot_results"][0].get(key)
            row.append("-" if since is None else f"{since:.0f}")
        print("| " + " | ".join(row) + " |")
PY
