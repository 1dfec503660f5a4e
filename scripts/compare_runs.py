"""Compares two sets of runs of the same seeds (for example batch mode and the
DDS deployment): per seed the first meeting and the rendezvous side by side,
R and mean t with 95% intervals, the paired-bootstrap 95% interval of the
ratio of mean t (B over A, seeds where both met), and the control-loop stalls
of B when it is a deployment.
Usage: python3 scripts/compare_runs.py DIR_A DIR_B SEEDS  (runs in DIR/sN/)"""
import json
import math
import random
import sys
from statistics import mean, median, stdev

dir_a, dir_b, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
T975 = {1: 12.71, 2: 4.30, 3: 3.18, 4: 2.78, 5: 2.57, 6: 2.45, 7: 2.36, 8: 2.31, 9: 2.26,
        10: 2.23, 11: 2.20, 12: 2.18, 13: 2.16, 14: 2.14, 15: 2.13, 16: 2.12, 17: 2.11,
        18: 2.10, 19: 2.09}


def load(d, seed):
    r = json.load(open(f"{d}/s{seed}/result.json"))
    first = next((e["time_s"] for e in r["cluster_events"] if e["kind"] == "merge"), None)
    return {"met": r["rendezvous"], "t": r["time_s"], "first": first,
            "agents": r.get("deployment", {}).get("agents", [])}


def fmt(x):
    return "-" if x is None else f"{x:.1f}"


a = {s: load(dir_a, s) for s in range(1, seeds + 1)}
b = {s: load(dir_b, s) for s in range(1, seeds + 1)}
print("| seed | first meeting A (s) | first meeting B (s) | within 10% | rendezvous A (s) | rendezvous B (s) |")
print("|---|---|---|---|---|---|")
agree = 0
for s in range(1, seeds + 1):
    fa, fb = a[s]["first"], b[s]["first"]
    ok = fa is not None and fb is not None and abs(fb - fa) <= 0.1 * max(fa, fb)
    agree += ok
    ta = a[s]["t"] if a[s]["met"] else None
    tb = b[s]["t"] if b[s]["met"] else None
    print(f"| {s} | {fmt(fa)} | {fmt(fb)} | {'yes' if ok else 'no'} | {fmt(ta)} | {fmt(tb)} |")
print(f"\nfirst meeting within 10%: {agree} of {seeds} seeds\n")

print("| mode | R | mean t (s) | 95% CI of mean t (Student t, runs that met) |")
print("|---|---|---|---|")
for name, runs in (("A " + dir_a, a), ("B " + dir_b, b)):
    times = [r["t"] for r in runs.values() if r["met"]]
    m = mean(times) if times else float("nan")
    ci = "-"
    if len(times) > 1:
        h = T975.get(len(times) - 1, 2.0) * stdev(times) / math.sqrt(len(times))
        ci = f"[{m - h:.0f}, {m + h:.0f}]"
    print(f"| {name} | {len(times) / seeds:.2f} | {m:.0f} | {ci} |")

both = [s for s in a if a[s]["met"] and b[s]["met"]]
if both:
    rng = random.Random(1)
    ratios = []
    for _ in range(10000):
        pick = [rng.choice(both) for _ in both]
        ratios.append(mean(b[s]["t"] for s in pick) / mean(a[s]["t"] for s in pick))
    ratios.sort()
    point = mean(b[s]["t"] for s in both) / mean(a[s]["t"] for s in both)
    print(f"\nratio of mean t, B over A, {len(both)} seeds where both met: {point:.2f}, "
          f"paired bootstrap 95% [{ratios[249]:.2f}, {ratios[9749]:.2f}]")

stalls = [(r.get("control_stall_max_s"), r.get("control_stall_p99_s"), r.get("control_stall_merging_max_s"))
          for run in b.values() for r in run["agents"]]
stalls = [x for x in stalls if x[0] is not None]
if stalls:
    worst = [x[0] for x in stalls]
    p99 = [x[1] for x in stalls]
    merging = [x[2] for x in stalls]
    print(f"\nB's control-loop stalls over {len(stalls)} agents (simulated s): "
          f"worst median {median(worst):.2f}, max {max(worst):.2f}; p99 median {median(p99):.3f}, "
          f"max {max(p99):.3f}; worst while merging median {median(merging):.2f}, max {max(merging):.2f}; "
          f"agents whose worst merging stall < 0.1 s: {sum(m < 0.1 for m in merging)} of {len(merging)}")
