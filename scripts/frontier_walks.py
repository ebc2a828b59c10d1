#!/usr/bin/env python3
"""Each frontier or approach walk of a traced episode (`toponav episode --trace`), one line each.

usage: frontier_walks.py TRACE.csv

Per walk: its steps, its goal (map frame), where the estimate ended and how far that is from the
goal, the true pose there (start frame) and the position error, the bumps of its last three
steps, and its closing look-around: steps, how many with the map-write gate open, and the
filter's position sigma. A walk that ends far from its goal stopped short (bumps or timeout); a
look-around with the gate closed throughout drew nothing (unless map.explored.closedGateSd).
"""
import csv
import math
import sys


def walks(rows):
    i = 0
    while i < len(rows):
        if rows[i]["phase"] != "explore":
            i += 1
            continue
        j = i
        while j < len(rows) and rows[j]["phase"] == "explore":
            j += 1
        k = j
        while k < len(rows) and rows[k]["phase"] == "look-around":
            k += 1
        yield rows[i:j], rows[j:k]
        i = j


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        rows = list(csv.DictReader(f))
    if rows and "walk_goal_x" not in rows[0]:
        sys.exit(f"{sys.argv[1]}: no walk_goal_x column (a trace from before it was added)")
    print("walk  steps        goal (map)      end estimate  to goal  true (start)    error"
          "  bumps  look  open  sigma")
    for n, (walk, look) in enumerate(walks(rows)):
        goal = next((r for r in reversed(walk) if r["walk_goal_x"]), None)
        end = walk[-1]
        ex, ez, tx, tz = (float(end[c]) for c in ("est_x", "est_z", "true_x", "true_z"))
        gx, gz = (float(goal["walk_goal_x"]), float(goal["walk_goal_z"])) if goal else (math.nan,) * 2
        bumps = sum(int(r["collided"]) for r in walk[-3:])
        sds = [float(r["pos_sd"]) for r in look] or [math.nan]
        print(f"{n:4d}  {int(walk[0]['step']):5d}-{int(end['step']):5d}  {gx:6.2f},{gz:6.2f}"
              f"  {ex:6.2f},{ez:6.2f}  {math.hypot(ex - gx, ez - gz):7.2f}  {tx:6.2f},{tz:6.2f}"
              f"  {math.hypot(tx - ex, tz - ez):5.2f}  {bumps:5d}  {len(look):4d}"
              f"  {sum(int(r['map_write']) for r in look):4d}  {min(sds):.2f}-{max(sds):.2f}")


if __name__ == "__main__":
    main()
