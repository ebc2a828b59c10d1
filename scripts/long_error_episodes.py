#!/usr/bin/env python3
"""Counts the episodes whose position error stays above a threshold for more than N steps in a
row, from the trace-<seed>.csv files that `toponav episode --trace --out DIR` writes (true and
estimated pose per step, both in the start-aligned frame).

    python3 scripts/long_error_episodes.py DIR [DIR ...] [--metres 2] [--steps 200]
"""
import argparse
import csv
import glob
import math
import os


def longest_run(path, metres):
    run = worst = 0
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            e = math.hypot(float(row["est_x"]) - float(row["true_x"]),
                           float(row["est_z"]) - float(row["true_z"]))
            run = run + 1 if e > metres else 0
            worst = max(worst, run)
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--metres", type=float, default=2.0)
    ap.add_argument("--steps", type=int, default=200)
    a = ap.parse_args()
    for d in a.dirs:
        traces = sorted(glob.glob(os.path.join(d, "trace-*.csv")))
        if not traces:
            raise SystemExit(f"{d}: no trace-*.csv (run toponav episode with --trace)")
        bad = sum(longest_run(t, a.metres) > a.steps for t in traces)
        print(f"{d}: {bad} of {len(traces)} episodes with the position error above "
              f"{a.metres:g} m for more than {a.steps} steps in a row")


if __name__ == "__main__":
    main()
