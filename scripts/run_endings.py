#!/usr/bin/env python3
"""How each campaign cell's runs ended, per method: met, every robot done
exploring first, time limit; robots stopped for good (stuck, or with no
frontier left: goal handling "authors"), and when the non-meeting runs'
robots finished exploring. Reads DIR/runs/*.json (a campaign's --out).

usage: run_endings.py DIR
"""
import collections
import glob
import json
import os
import statistics
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    cells = collections.OrderedDict()
    for path in sorted(glob.glob(os.path.join(sys.argv[1], "runs", "*.json"))):
        with open(path) as handle:
            result = json.load(handle)
        key = (os.path.basename(path).rsplit("-", 2)[0], result["method"])
        cell = cells.setdefault(key, collections.Counter(finish=[]))
        cell["runs"] += 1
        cell[result["end_reason"]] += 1
        robots = result["robot_results"]
        cell["stuck"] += sum(robot.get("stopped_stuck", False) for robot in robots)
        cell["no_frontiers"] += sum(robot.get("stopped_without_frontiers", False) for robot in robots)
        if not result["rendezvous"]:
            cell["finish"] += [robot["finish_time_s"] for robot in robots if robot["finish_time_s"] is not None]
    print("| cell | method | runs | met | all done exploring | time limit | robots stuck for good "
          "| robots out of frontiers | median finish of non-meeting runs' robots (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (cell, method), counts in cells.items():
        finish = counts["finish"]
        print("| %s | %s | %d | %d | %d | %d | %d | %d | %s |" % (
            cell, method.upper(), counts["runs"], counts["rendezvous"], counts["exploration_complete"],
            counts["time_limit"], counts["stuck"], counts["no_frontiers"],
            "%.0f" % statistics.median(finish) if finish else "-"))


if __name__ == "__main__":
    main()
