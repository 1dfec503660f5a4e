#!/usr/bin/env bash
# Re-traces the authors' five buildings (maps/authors/) from the first frames
# of their result videos (maps/authors/frames/), with the overlays in
# docs/images/authors/. Robot markers are matplotlib's first three colours
# (robot 1 blue, 2 orange, 3 green) at the launch files' start positions; the
# 5- and 8-robot starts of Ring and Office are checked for free space.
# Intel has no launch file: its scale is inferred (see maps/authors/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/rendezvous
[ -x "$bin" ] || bash scripts/build.sh
frames=maps/authors/frames
blue=1f77b4 orange=ff7f0e green=2ca02c
trace() {  # name, then the tracer's options
  local name=$1
  shift
  "$bin" map trace "$frames/$name.png" "$@" --out "maps/authors/$name.yaml" \
    --overlay "docs/images/authors/$name-overlay.png" --report "maps/authors/$name.trace.json"
}
mkdir -p docs/images/authors
trace ring --marker $blue=-37,22 --marker $orange=-5,23 --marker $green=42,27 \
  --check 25,-15 --check -32,-33 --check 3,-30 --check -21,-3 --check 40,-22
trace office --marker $blue=-13,14 --marker $orange=18,-5 --marker $green=-16,-28 \
  --check 36,-30 --check 11,-30 --check -16,-10 --check 4,-20 --check -5,-1
trace campus-1 --marker $blue=-3,9 --marker $orange=20,10 --marker $green=4,33
trace campus-2 --marker $blue=0,1 --marker $orange=25,39 --marker $green=21,12
trace intel --marker $blue --marker $orange --marker $green --pixels-per-metre 14.57
