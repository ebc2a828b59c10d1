#!/usr/bin/env python3
"""Counts the bumps (forward steps with the collision flag) of each episode by the controller's
phase, and the step at which the position error first passes a threshold with the bumps made
until then, from the trace-<seed>.csv files that `toponav episode --trace --out DIR` writes.

    python3 scripts/bumps_by_phase.py DIR [DIR ...] [--metres 1]

"false odometry" is what the estimate moved minus what the body moved over the bumped steps:
the part of the error the bumps made, when the motion model predicts a blocked step as a
whole one.
"""
import argparse
import collections
import csv
import glob
import math
import os


def episode(path, metres):
    bumps = collections.Counter()
    false_odometry = collections.Counter()
    first = None
    prev = None
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if prev is not None and row["action"] == "F" and row["collided"] == "1":
                phase = row["phase"]
                bumps[phase] += 1
                moved = math.hypot(float(row["true_x"]) - float(prev["true_x"]),
                                   float(row["true_z"]) - float(prev["true_z"]))
                believed = math.hypot(float(row["est_x"]) - float(prev["est_x"]),
                                      float(row["est_z"]) - float(prev["est_z"]))
                false_odometry[phase] += believed - moved
            error = math.hypot(float(row["est_x"]) - float(row["true_x"]),
                               float(row["est_z"]) - float(row["true_z"]))
            if first is None and error > metres:
                first = (int(row["step"]), dict(bumps))
            prev = row
    return bumps, false_odometry, first


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--metres", type=float, default=1.0)
    a = ap.parse_args()
    total = collections.Counter()
    total_false = collections.Counter()
    for d in a.dirs:
        for path in sorted(glob.glob(os.path.join(d, "trace-*.csv"))):
            bumps, false_odometry, first = episode(path, a.metres)
            total.update(bumps)
            total_false.update(false_odometry)
            seed = os.path.basename(path)[len("trace-"):-len(".csv")]
            where = ("never" if first is None else
                     f"step {first[0]} after {sum(first[1].values())} bumps {first[1]}")
            print(f"{seed}: {sum(bumps.values())} bumps {dict(bumps)}; "
                  f"error first above {a.metres} m: {where}")
    n = sum(total.values())
    print(f"all: {n} bumps", {k: f"{v} ({100 * v / n:.0f} %)" for k, v in total.items()} if n else "")
    print("false odometry (m):", {k: round(v, 1) for k, v in total_false.items()})


if __name__ == "__main__":
    main()
