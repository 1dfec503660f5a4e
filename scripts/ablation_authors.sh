#!/usr/bin/env bash
# The factorial ablation of the authors'-setup grid: the five 3-robot cells
# of config/campaigns/table1-authors-m3.json, and each factor switched to
# ours alone, SEEDS paired seeds each (default 5). Writes one campaign per
# factor under out/ablation/ (resumable, like any campaign) and prints one
# table of R and Delta_t with 95% intervals per factor and environment
# (scripts/ablation_table.py).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-5}
bin=build/bin/rendezvous
[ -x "$bin" ] || bash scripts/build.sh
authors=config/campaigns/table1-authors-m3.json
run() {  # factor name, campaign file, then --set options
  local name=$1 file=$2
  shift 2
  "$bin" campaign --config "$file" --seeds "$seeds" --out "out/ablation/$name" --quiet "$@"
}
# The all-authors cells are the authors'-setup grid's 3-robot cells: reuse
# that grid's runs when it has been run (same configs, so the campaign takes
# them as done).
mkdir -p out/ablation/authors/runs
for run in out/table1-authors/runs/*-m3-*.json; do
  [ -e "$run" ] && cp -n "$run" out/ablation/authors/runs/
done
run authors "$authors"
run starts "$authors" --set 'starts.poses=[]'
run goal_handling "$authors" --set exploration.goal_handling=ours
run unknown_space "$authors" --set exploration.plan_through_unknown=false
run virtual_frontiers "$authors" --set trace.virtual_frontier_geometry=ours
run cluster_model "$authors" --set team.cluster_model=ours --set team.wait_for_followers_m=1.2
# Our buildings come with random starts: the authors' starts are in their frames.
run buildings config/campaigns/table1-m3.json --set exploration.goal_handling=authors \
  --set trace.virtual_frontier_geometry=authors --set team.cluster_model=authors --set team.wait_for_followers_m=0 \
  --set exploration.plan_through_unknown=true
python3 scripts/ablation_table.py out/ablation authors starts goal_handling unknown_space virtual_frontiers \
  cluster_model buildings
