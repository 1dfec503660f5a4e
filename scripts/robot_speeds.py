#!/usr/bin/env python3
"""Robot speeds in a campaign's runs, measured as the authors' result videos
allow (docs/table1.md): each robot's position every STEP simulated seconds
(default 10, one video frame), straight-line distance per step; a step
faster than 0.05 m/s counts as moving. Per cell and method: the mean speed
while moving and overall (distance over the run's time), over all robots
of all runs. Reads DIR/runs/*.json (a campaign's --out).

usage: robot_speeds.py DIR [STEP]
"""
import collections
import glob
import json
import math
import os
import sys

MOVING_MPS = 0.05


def robot_steps(trajectory, step_s):
    """(distance, seconds) per step of step_s along [t, x, y, theta] rows."""
    steps = []
    last = None
    for t, x, y, _ in trajectory:
        if last is None or t - last[0] >= step_s - 1e-6:
            if last is not None:
                steps.append((math.hypot(x - last[1], y - last[2]), t - last[0]))
            last = (t, x, y)
    return steps


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    step_s = float(sys.argv[2]) if len(sys.argv) == 3 else 10.0
    cells = collections.OrderedDict()
    for path in sorted(glob.glob(os.path.join(sys.argv[1], "runs", "*.json"))):
        with open(path) as handle:
            result = json.load(handle)
        key = (os.path.basename(path).rsplit("-", 2)[0], result["method"].upper())
        cell = cells.setdefault(key, collections.Counter())
        for robot in result["robot_results"]:
            for distance, seconds in robot_steps(robot["trajectory"], step_s):
                cell["distance"] += distance
                cell["seconds"] += seconds
                if distance / seconds > MOVING_MPS:
                    cell["moving_distance"] += distance
                    cell["moving_seconds"] += seconds
    print("| cell | method | moving (m/s) | overall (m/s) | moving share |")
    print("|---|---|---|---|---|")
    for (name, method), cell in cells.items():
        moving = cell["moving_distance"] / cell["moving_seconds"] if cell["moving_seconds"] else float("nan")
        overall = cell["distance"] / cell["seconds"] if cell["seconds"] else float("nan")
        share = cell["moving_seconds"] / cell["seconds"] if cell["seconds"] else float("nan")
        print(f"| {name} | {method} | {moving:.3f} | {overall:.3f} | {share:.2f} |")


if __name__ == "__main__":
    main()
