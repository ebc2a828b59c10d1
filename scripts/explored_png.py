#!/usr/bin/env python3
"""Draws explored-floor dumps (`toponav episode --dump-explored N`) as one PNG, panels side by side.

usage: explored_png.py OUT.png DUMP.jsonl[:STEP] ...   (STEP: the dump line of that step; default
the last line). Map frame, x to the right, z down; every panel has the same scale and bounds.

Colours: dark = never seen; light grey = free and reachable by a frontier walk from the estimate;
blue-grey = free, not reachable; brown = occupied; cyan = frontier; yellow = a goal a walk would
take; red = bumped; orange = tried goals; blue = the walk ahead; green = the estimate; magenta =
the true pose, a smaller square; white = the targets (true pose and targets in the start frame,
which the map frame starts as).
Pure Python (zlib): the machine has no imaging library.
"""
import json
import struct
import sys
import zlib

SCALE = 6  # pixels per cell
COLOURS = {
    "unknown": (40, 40, 40), "free": (200, 200, 200), "unreachable": (120, 130, 160),
    "occupied": (90, 60, 60), "frontier": (0, 200, 220), "goal": (250, 220, 0),
    "bump": (230, 0, 0), "tried": (255, 140, 0), "walk": (40, 80, 255),
    "estimate": (0, 220, 0), "true": (230, 0, 230), "target": (255, 255, 255),
    "gap": (255, 255, 255),
}


def load(arg):
    path, _, step = arg.partition(":")
    with open(path) as f:
        lines = [json.loads(l) for l in f if l.strip()]
    if not lines:
        sys.exit(f"{path}: no dump lines")
    if not step:
        return lines[-1]
    for line in lines:
        if line["step"] == int(step):
            return line
    sys.exit(f"{path}: no dump at step {step} (steps {[l['step'] for l in lines]})")


def cell_of(p, size):
    return int(p[0] // size), int(p[1] // size)


def paint(d):
    g = d["grid"]
    size = g["cellSize"]
    cells = {}
    reach = {tuple(c) for c in g["reachable"]}
    for c in g["free"]:
        cells[tuple(c)] = "free" if tuple(c) in reach else "unreachable"
    for key in ("occupied", "frontier", "goals", "bumps"):
        for c in g[key]:
            cells[tuple(c)] = {"goals": "goal", "bumps": "bump"}.get(key, key)
    marks = [(cell_of(p, size), "walk") for p in d["walk"]]
    marks += [(cell_of(p, size), "tried") for p in d["tried"]]
    marks += [(cell_of(p, size), "target") for p in d.get("targets", [])]
    marks += [(cell_of(d["estimate"], size), "estimate"), (cell_of(d["true"], size), "true")]
    return cells, marks


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    panels = [paint(load(a)) for a in sys.argv[2:]]
    keys = [c for cells, marks in panels for c in list(cells) + [m[0] for m in marks]]
    i0, i1 = min(k[0] for k in keys) - 2, max(k[0] for k in keys) + 2
    k0, k1 = min(k[1] for k in keys) - 2, max(k[1] for k in keys) + 2
    w, h = (i1 - i0 + 1) * SCALE, (k1 - k0 + 1) * SCALE
    gap = 4
    width = len(panels) * w + (len(panels) - 1) * gap
    img = [[COLOURS["gap"]] * width for _ in range(h)]
    for n, (cells, marks) in enumerate(panels):
        x0 = n * (w + gap)
        for y in range(h):
            img[y][x0:x0 + w] = [COLOURS["unknown"]] * w

        def fill(c, colour, inset=0):
            x, y = x0 + (c[0] - i0) * SCALE, (c[1] - k0) * SCALE
            for yy in range(y + inset, y + SCALE - inset):
                img[yy][x + inset:x + SCALE - inset] = [colour] * (SCALE - 2 * inset)

        for c, kind in cells.items():
            fill(c, COLOURS[kind])
        for c, kind in marks:
            # The true pose inside the estimate's cell, so that both show where they meet.
            fill(c, COLOURS[kind], {"estimate": 0, "true": 2, "target": 0}.get(kind, 1))
    raw = b"".join(b"\0" + bytes(v for px in row for v in px) for row in img)
    png = b"\x89PNG\r\n\x1a\n"
    for tag, data in ((b"IHDR", struct.pack(">IIBBBBB", width, h, 8, 2, 0, 0, 0)),
                      (b"IDAT", zlib.compress(raw, 9)), (b"IEND", b"")):
        png += struct.pack(">I", len(data)) + tag + data
        png += struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    with open(sys.argv[1], "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main()
