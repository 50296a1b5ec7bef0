#!/usr/bin/env python3
"""Independent check of a gullpath trajectory against the map file itself (design.md §1).

Usage: check_clearance.py MAP PLAN_JSON [--resolution M] [--unknown-free]

MAP is the map the plan used: an 8-bit greyscale PNG (grey < 128 is an obstacle; give
--resolution, default 0.1), a ROS map_server .yaml (with its P5 .pgm), or a Moving AI .map
(one cell = --resolution m, default 1). The map is decoded here, with the standard library
only, not by gullpath. The obstacle model: the union of the closed squares of the occupied
pixels, and the map border is a wall.

Checks, for `trajectory` in PLAN_JSON:
  - every point keeps a Euclidean distance >= robot_radius from every occupied pixel square
    and from the border (reported: the minimum, and the number of violations);
  - the points run from start to goal, at most 0.1 m apart;
  - length_m <= 1.05 x reference.exact_upper_m (else visibility_optimum_m), and never below
    reference.exact_lower_m (the paper's method only: --max-ratio
    sets it, e.g. higher for baselines);
  - max_curvature <= max_curvature_limit, or pieces are declared in `fallbacks` (Bezier
    trajectories; a baseline's polyline has no curvature bound).
Prints one line; exits 1 on any failure.
"""

from __future__ import annotations

import json
import math
import struct
import sys
import zlib
from pathlib import Path


def decode_png_grey(data: bytes) -> tuple[int, int, list[bytes]]:
    """Rows of an 8-bit greyscale, non-interlaced PNG (top row first)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        pos += 12 + length
    if header is None:
        raise ValueError("no IHDR")
    width, height, depth, colour, _, _, interlace = header
    if depth != 8 or colour != 0 or interlace != 0:
        raise ValueError(f"only 8-bit grey non-interlaced PNGs are supported (depth {depth}, colour type {colour})")
    raw = zlib.decompress(b"".join(idat))
    rows, prev = [], bytearray(width)
    for r in range(height):
        line = raw[r * (width + 1) : (r + 1) * (width + 1)]
        f, cur = line[0], bytearray(line[1:])
        for i in range(width):
            a = cur[i - 1] if i else 0
            b = prev[i]
            c = prev[i - 1] if i else 0
            if f == 1:
                cur[i] = (cur[i] + a) & 255
            elif f == 2:
                cur[i] = (cur[i] + b) & 255
            elif f == 3:
                cur[i] = (cur[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                cur[i] = (cur[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(cur))
        prev = cur
    return width, height, rows


def decode_pgm(data: bytes) -> tuple[int, int, list[bytes]]:
    """Rows of a binary (P5) 8-bit PGM."""
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        start = pos
        while not data[pos : pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    pos += 1
    if fields[0] != b"P5" or int(fields[3]) != 255:
        raise ValueError("only binary 8-bit PGM (P5, maxval 255) is supported")
    w, h = int(fields[1]), int(fields[2])
    return w, h, [data[pos + r * w : pos + (r + 1) * w] for r in range(h)]


def load(map_path: Path, resolution: float | None, unknown_free: bool):
    """(occupied rows as lists of bool, top row first), resolution, origin (x, y)."""
    suffix = map_path.suffix.lower()
    if suffix == ".png":
        w, h, rows = decode_png_grey(map_path.read_bytes())
        return [[v < 128 for v in row] for row in rows], resolution or 0.1, (0.0, 0.0)
    if suffix == ".map":
        lines = map_path.read_text().replace("\r", "").split("\n")
        grid = lines[lines.index("map") + 1 :]
        h = int(next(l.split()[1] for l in lines if l.startswith("height")))
        return [[c not in ".GS" for c in row] for row in grid[:h]], resolution or 1.0, (0.0, 0.0)
    if suffix in (".yaml", ".yml"):
        conf = {}
        for line in map_path.read_text().splitlines():
            if ":" in line and not line.lstrip().startswith("#"):
                key, value = line.split(":", 1)
                conf[key.strip()] = value.split("#")[0].strip()
        image = map_path.parent / conf["image"]
        w, h, rows = decode_pgm(image.read_bytes())
        negate = conf.get("negate", "0") in ("1", "true", "True")
        occ_t = float(conf.get("occupied_thresh", 0.65))
        free_t = float(conf.get("free_thresh", 0.196))
        origin = [float(v) for v in conf["origin"].strip("[]").split(",")]

        def occupied(v: int) -> bool:
            p = v / 255 if negate else (255 - v) / 255
            if p > occ_t:
                return True
            if p < free_t:
                return False
            return not unknown_free

        return [[occupied(v) for v in row] for row in rows], float(conf["resolution"]), (origin[0], origin[1])
    raise ValueError(f"unsupported map type {suffix}")


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("map", type=Path)
    parser.add_argument("plan_json", type=Path)
    parser.add_argument("--resolution", type=float)
    parser.add_argument("--unknown-free", action="store_true")
    parser.add_argument("--max-ratio", type=float, default=1.05)
    a = parser.parse_args(argv)
    map_path, json_path, resolution = a.map, a.plan_json, a.resolution
    occ, res, (ox, oy) = load(map_path, resolution, a.unknown_free)
    h, w = len(occ), len(occ[0])
    doc = json.loads(json_path.read_text())
    t = doc["trajectory"]
    r = doc["robot_radius"]
    pts = t["points"]
    errs = []
    if pts[0] != doc["start"] or pts[-1] != doc["goal"]:
        errs.append("trajectory does not run from start to goal")
    gaps = [math.dist(a, b) for a, b in zip(pts, pts[1:])]
    if gaps and max(gaps) > 0.1 + 1e-9:
        errs.append(f"points up to {max(gaps):.4f} m apart (> 0.1)")
    reach = int(math.ceil(r / res)) + 1
    min_clear, violations, worst = math.inf, 0, None
    for x, y in pts:
        qx, qy = (x - ox) / res, (y - oy) / res  # in pixels, y up from the bottom edge
        d = min(qx, w - qx, qy, h - qy) * res  # the border wall
        c0, c1 = max(0, int(qx) - reach), min(w - 1, int(qx) + reach)
        b0, b1 = max(0, int(qy) - reach), min(h - 1, int(qy) + reach)
        for b in range(b0, b1 + 1):
            row = occ[h - 1 - b]
            for c in range(c0, c1 + 1):
                if row[c]:
                    dx = max(c - qx, qx - (c + 1), 0.0)
                    dy = max(b - qy, qy - (b + 1), 0.0)
                    d = min(d, math.hypot(dx, dy) * res)
        if d < r:
            violations += 1
        if d < min_clear:
            min_clear, worst = d, (x, y)
    if violations:
        errs.append(f"{violations} points closer than R = {r} m (min {min_clear:.5f} m at {worst})")
    # The yardstick is the exact optimum's upper bound in the pixel model when the JSON has it
    # (the c-space optimum otherwise); a path below the exact lower bound is impossible.
    reference = doc.get("reference") or {}
    ref = reference.get("exact_upper_m", reference.get("visibility_optimum_m"))
    if ref is None or t["length_m"] > a.max_ratio * ref:
        errs.append(f"length {t['length_m']:.3f} m > {a.max_ratio} x reference {ref}")
    low = reference.get("exact_lower_m")
    if low is not None and t["length_m"] < low * (1 - 1e-9):
        errs.append(f"length {t['length_m']:.6f} m is below the exact lower bound {low} m")
    smoothed = t.get("smoothed", True)
    if smoothed and t["max_curvature"] > t["max_curvature_limit"] + 1e-9:
        errs.append(f"max curvature {t['max_curvature']} > limit {t['max_curvature_limit']}")
    shown = f"{min_clear:.4f}" if min_clear < r + reach * res else f">= {r + (reach - 1) * res:.2f}"
    curvature = (
        f"max curvature {t['max_curvature']:.3f} <= {t['max_curvature_limit']}, "
        f"{len(t['fallbacks'])} straight fallbacks"
        if smoothed
        else f"a polyline from {doc.get('planner')}"
    )
    summary = (
        f"{len(pts)} points, min clearance {shown} m (R = {r}), length {t['length_m']:.3f} m "
        f"= {t['length_m'] / ref:.4f} x reference, {curvature}"
        if ref
        else ""
    )
    if errs:
        print(f"FAIL {json_path}: " + "; ".join(errs))
        return 1
    print(f"ok   {json_path}: {summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
