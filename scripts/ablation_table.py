#!/usr/bin/env python3
"""One Markdown table of R and Delta_t per factor and environment, from the
table.json of each campaign under DIR (scripts/ablation_authors.sh).

usage: ablation_table.py DIR BASE FACTOR...   (BASE: the all-authors campaign)
"""
import json
import os
import sys


def interval(values, digits=2):
    if not values:
        return "-"
    return "[%.*f, %.*f]" % (digits, values[0], digits, values[1])


def number(value, digits=2):
    return "-" if value is None else "%.*f" % (digits, value)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    directory, names = sys.argv[1], sys.argv[2:]
    rows = []
    for name in names:
        path = os.path.join(directory, name, "table.json")
        with open(path) as handle:
            table = json.load(handle)
        for cell in table["cells"]:
            fbr, fbe = cell["methods"]["fbr"], cell["methods"]["fbe"]
            rows.append("| %s | %s | %d/%d %s | %d/%d %s | %s %s | %s %s | %s %s |" % (
                "all the authors'" if name == names[0] else name.replace("_", " ") + ": ours",
                cell["environment"],
                fbr["rendezvous"], fbr["runs"], interval(fbr["R_ci95"]),
                fbe["rendezvous"], fbe["runs"], interval(fbe["R_ci95"]),
                number(fbr["t_s"]["mean"], 0), number(fbe["t_s"]["mean"], 0),
                number(cell["delta_t"]), interval(cell["delta_t_ci95"]),
                number(cell["delta_t_censored"]), interval(cell["delta_t_censored_ci95"])))
    print("| factor switched | environment | FBR met [95% CI of R] | FBE met [95% CI of R] | t FBR, FBE (s) "
          "| Delta_t [95% CI] | Delta_t censored [95% CI] |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
