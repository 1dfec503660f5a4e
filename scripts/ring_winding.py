#!/usr/bin/env python3
"""Which way round the ring each robot drove before its team met.

Reads the Ring runs of a campaign's output (runs/ring-m*-*.json) and, per
run, each robot's net winding about the ring's centre, in laps (positive
counter-clockwise), from its trajectory up to the rendezvous (or the run's
end). Prints one line per seed (FBR beside FBE) and, for the seeds grouped
by which method met sooner, how many runs had every robot winding the same
way round. Standard library only.

    python3 scripts/ring_winding.py out/ring-m3-30 [--robots 3]
"""
import argparse
import glob
import json
import math
import os
import sys


def net_laps(trajectory, centre, until_s):
    laps, previous = 0.0, None
    for time_s, x, y, _ in trajectory:
        if time_s > until_s:
            break
        angle = math.atan2(y - centre[1], x - centre[0])
        if previous is not None:
            laps += math.remainder(angle - previous, 2.0 * math.pi)
        previous = angle
    return laps / (2.0 * math.pi)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaign", help="a campaign's --out directory")
    parser.add_argument("--robots", type=int, default=3)
    args = parser.parse_args()
    paths = sorted(glob.glob(os.path.join(args.campaign, "runs", f"ring-m{args.robots}-*.json")))
    if not paths:
        sys.exit(f"{args.campaign}: no runs/ring-m{args.robots}-*.json")
    runs = {}
    for path in paths:
        with open(path) as file:
            result = json.load(file)
        runs[(result["method"], result["seed"])] = result
    # The ring's centre: the middle of the box around every trajectory point.
    points = [(s[1], s[2]) for r in runs.values() for robot in r["robot_results"] for s in robot["trajectory"]]
    centre = (0.5 * (min(p[0] for p in points) + max(p[0] for p in points)),
              0.5 * (min(p[1] for p in points) + max(p[1] for p in points)))

    def summary(method, seed):
        result = runs.get((method, seed))
        if result is None:
            return None
        until_s = result["time_s"] if result["time_s"] is not None else result["sim_time_s"]
        laps = [net_laps(robot["trajectory"], centre, until_s) for robot in result["robot_results"]]
        return result["time_s"], laps, all(l > 0 for l in laps) or all(l < 0 for l in laps)

    print("seed | FBR t (s) | FBR laps per robot | FBE t (s) | FBE laps per robot")
    groups = {"FBR sooner": [], "FBE sooner": [], "only FBR met": [], "only FBE met": []}
    for seed in sorted({seed for _, seed in runs}):
        fbr, fbe = summary("fbr", seed), summary("fbe", seed)
        if fbr is None or fbe is None:
            continue
        show = lambda s: ("-" if s[0] is None else f"{s[0]:.1f}", " ".join(f"{l:+.2f}" for l in s[1]))
        print(f"{seed} | {show(fbr)[0]} | {show(fbr)[1]} | {show(fbe)[0]} | {show(fbe)[1]}")
        if fbr[0] is not None and fbe[0] is not None and fbr[0] != fbe[0]:
            groups["FBR sooner" if fbr[0] < fbe[0] else "FBE sooner"].append((fbr, fbe))
        elif fbr[0] is not None and fbe[0] is None:
            groups["only FBR met"].append((fbr, fbe))
        elif fbe[0] is not None and fbr[0] is None:
            groups["only FBE met"].append((fbr, fbe))
    print()
    print("seeds | count | FBR runs with every robot the same way round | FBE runs")
    for name, pairs in groups.items():
        print(f"{name} | {len(pairs)} | {sum(p[0][2] for p in pairs)} | {sum(p[1][2] for p in pairs)}")


if __name__ == "__main__":
    main()
