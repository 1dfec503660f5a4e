"""Reruns stored batch runs with the current binary and says whether each
result is the same, field for field, except wall-clock figures.
Usage: python3 scripts/same_results.py [--set KEY=VALUE ...] RUN.json [RUN.json ...]
(RUN.json: a result.json, or a campaign's runs/<name>.json; its "config" is rerun,
with the --set overrides: keys the stored config lacks take today's defaults.)
Fields the stored result lacks (added since) are listed, not compared.
Exit 0 when every run is the same."""
import json
import os
import subprocess
import sys
import tempfile

# Wall-clock figures, and the config (the input; newer binaries write keys older ones lacked).
WALL = {"wall_time_s", "real_time_factor", "map_path", "config"}


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in WALL}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def first_difference(a, b, path="", added=None):
    if type(a) is not type(b):
        return path or "/"
    if isinstance(a, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a and added is not None:
                added.add(key)
                continue
            if key not in a or key not in b:
                return f"{path}/{key}"
            found = first_difference(a[key], b[key], f"{path}/{key}", added)
            if found:
                return found
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            found = first_difference(x, y, f"{path}[{i}]", added)
            if found:
                return found
        return None
    return None if a == b else f"{path}: {a} vs {b}"


binary = os.path.join(os.path.dirname(__file__), "..", "build", "bin", "rendezvous")
arguments = sys.argv[1:]
overrides = []
while len(arguments) >= 2 and arguments[0] == "--set":
    overrides += ["--set", arguments[1]]
    arguments = arguments[2:]
all_same = True
for stored_path in arguments:
    stored = json.load(open(stored_path))
    with tempfile.TemporaryDirectory() as tmp:
        config_path = os.path.join(tmp, "config.json")
        json.dump(dict(stored["config"], write_png=False), open(config_path, "w"))
        subprocess.run([binary, "run", "--quiet", "--config", config_path, "--out", os.path.join(tmp, "out")] + overrides,
                       check=True, stdout=subprocess.DEVNULL)
        fresh = json.load(open(os.path.join(tmp, "out", "result.json")))
    added = set()
    difference = first_difference(strip(stored), strip(fresh), added=added)
    all_same &= difference is None
    note = f" (new fields, not compared: {', '.join(sorted(added))})" if added else ""
    print(f"{stored_path}: {'same' if difference is None else 'DIFFERENT at ' + difference}{note}")
sys.exit(0 if all_same else 1)
