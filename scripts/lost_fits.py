#!/usr/bin/env python3
"""Why a lost filter stays lost: classifies every Kabsch fit taken while the position error is
above a threshold, from the trace-<seed>.csv files of `toponav episode --trace --out DIR`.

A fit is "true" when it lies within --near metres and --near-deg degrees of the true pose (a
filter re-initialised at it would be found again), "with the estimate" when it lies that close to
the drifted estimate instead (anchors written at the wrong pose: the map now agrees with the
filter), else "neither". "Usable" fits have the matches and objects recovery asks for by
default. Recoveries are counted over all steps; one that leaves the error above --wrong metres
is "wrong".

    python3 scripts/lost_fits.py DIR [DIR ...] [--metres 2] [--near 0.5] [--near-deg 15]
"""
import argparse
import csv
import glob
import math
import os


def angle_deg(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


def classify(path, a):
    c = dict(lost_steps=0, fits=0, usable=0, accepted=0, recovered=0, true=0, usable_true=0,
             with_est=0, neither=0, recovered_wrong=0, first_lost=-1)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            tx, tz, ty = float(row["true_x"]), float(row["true_z"]), float(row["true_yaw_deg"])
            ex, ez, ey = float(row["est_x"]), float(row["est_z"]), float(row["est_yaw_deg"])
            if int(row["recovered"]):  # counted wherever they happen
                c["recovered"] += 1
                c["recovered_wrong"] += math.hypot(ex - tx, ez - tz) > a.wrong
            if math.hypot(ex - tx, ez - tz) <= a.metres:
                continue
            if c["first_lost"] < 0:
                c["first_lost"] = int(row["step"])
            c["lost_steps"] += 1
            if not int(row["measured"]):
                continue
            mx, mz, my = float(row["meas_x"]), float(row["meas_z"]), float(row["meas_yaw_deg"])
            c["fits"] += 1
            usable = int(row["matches"]) >= a.min_matches and int(row["matched_objects"]) >= 2
            c["usable"] += usable
            c["accepted"] += int(row["accepted"])
            if math.hypot(mx - tx, mz - tz) <= a.near and angle_deg(my, ty) <= a.near_deg:
                c["true"] += 1
                c["usable_true"] += usable
            elif math.hypot(mx - ex, mz - ez) <= a.near and angle_deg(my, ey) <= a.near_deg:
                c["with_est"] += 1
            else:
                c["neither"] += 1
    return c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--metres", type=float, default=2.0)
    ap.add_argument("--near", type=float, default=0.5)
    ap.add_argument("--near-deg", type=float, default=15.0)
    ap.add_argument("--min-matches", type=int, default=6)
    ap.add_argument("--wrong", type=float, default=1.0,
                    help="a recovery that leaves the error above this many metres is wrong")
    a = ap.parse_args()
    keys = ["lost_steps", "fits", "usable", "accepted", "recovered", "true", "usable_true",
            "with_est", "neither", "recovered_wrong"]
    print("| run | episodes ever > --metres off | lost steps | fits per 100 lost steps | usable | accepted | "
          "true | usable & true | with the estimate | neither | recoveries, all steps (wrong) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for d in a.dirs:
        traces = sorted(glob.glob(os.path.join(d, "trace-*.csv")))
        if not traces:
            raise SystemExit(f"{d}: no trace-*.csv (run toponav episode with --trace)")
        total = dict.fromkeys(keys, 0)
        lost = 0
        for t in traces:
            c = classify(t, a)
            lost += c["lost_steps"] > 0
            for k in keys:
                total[k] += c[k]
        fits = max(total["fits"], 1)
        share = lambda k: f"{100.0 * total[k] / fits:.0f} %"
        print(f"| {os.path.basename(d.rstrip('/'))} | {lost} of {len(traces)} | "
              f"{total['lost_steps']} | {100.0 * total['fits'] / max(total['lost_steps'], 1):.1f} | "
              f"{share('usable')} | {share('accepted')} | {share('true')} | "
              f"{share('usable_true')} | {share('with_est')} | {share('neither')} | "
              f"{total['recovered']} ({total['recovered_wrong']}) |")


if __name__ == "__main__":
    main()
