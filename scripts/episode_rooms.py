#!/usr/bin/env python3
"""Whether each episode's start and first target lie in a named room of a Sweet Home 3D plan,
from the episode.json files that `toponav drive --scene H --seed S --actions L --no-frames
--out DIR` writes (start and targets in world metres), and, given an episodes.jsonl, the
genuine successes per group.

    python3 scripts/episode_rooms.py HOME.xml ROOM DIR [DIR ...] [--episodes FILE.jsonl ...]

HOME.xml is the plan (for an example home: unzip -p sweethome3d.jar
com/eteks/sweethome3d/io/resources/examples/H.xml); plan centimetres (x, y) are world (x, z)
metres, as the loader reads them. Rooms of every level with that name count.
"""
import argparse
import collections
import json
import os
import re
import sys


def rooms(xml, name):
    out = []
    for m in re.finditer(r"<room ([^>]*)>(.*?)</room>", xml, re.S):
        if re.search(r"name='%s'" % re.escape(name), m.group(1)):
            pts = re.findall(r"<point x='([-\d.eE]+)' y='([-\d.eE]+)'", m.group(2))
            out.append([(float(x) / 100, float(y) / 100) for x, y in pts])
    return out


def inside(poly, x, z):
    hit = False
    for (x1, z1), (x2, z2) in zip(poly, poly[1:] + poly[:1]):
        if (z1 > z) != (z2 > z) and x < x1 + (z - z1) * (x2 - x1) / (z2 - z1):
            hit = not hit
    return hit


def main():
    p = argparse.ArgumentParser()
    p.add_argument("home")
    p.add_argument("room")
    p.add_argument("dirs", nargs="+")
    p.add_argument("--episodes", nargs="*", default=[])
    a = p.parse_args()
    polys = rooms(open(a.home).read(), a.room)
    if not polys:
        sys.exit("%s: no room named '%s'" % (a.home, a.room))
    genuine = {}
    for f in a.episodes:
        for line in open(f):
            e = json.loads(line)
            genuine[e["seed"]] = e["genuine"]
    groups = collections.Counter()
    for d in a.dirs:
        e = json.load(open(os.path.join(d, "episode.json")))
        t = e["targets"][0]
        where = lambda x, z: a.room if any(inside(q, x, z) for q in polys) else "elsewhere"
        start, target = where(e["startX"], e["startZ"]), where(t["x"], t["z"])
        g = genuine.get(e["seed"])
        print("seed %d: start %s, first target %s%s" %
              (e["seed"], start, target, "" if g is None else ", genuine %s" % g))
        groups[(start, target, g)] += 1
    for (start, target, g), n in sorted(groups.items(), key=str):
        print("start %s, target %s%s: %d" %
              (start, target, "" if g is None else ", genuine %s" % g, n))


if __name__ == "__main__":
    main()
