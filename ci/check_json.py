#!/usr/bin/env python3
"""Check gullpath --json reports.

Usage: check_json.py PLAN_JSON [--parse-only FILE...]

PLAN_JSON (e.g. plan_s2.json) gets the full structural check; files after
--parse-only need only be a JSON object with a "version" key.
Prints one line per file; exits 1 on any failure.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path


def is_num(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def is_count(v: object) -> bool:
    return isinstance(v, int) and not isinstance(v, bool) and v >= 0


def check_plan(doc: object) -> list[str]:
    errs: list[str] = []
    if not isinstance(doc, dict):
        return ["top level is not an object"]
    for key in ("version", "scenario", "map", "robot_radius", "epsilon", "status", "obstacles", "timing_ms"):
        if key not in doc:
            errs.append(f"missing key '{key}'")
    if doc.get("status") != "ok":
        errs.append(f"status is {doc.get('status')!r}, want 'ok'")

    m = doc.get("map")
    if not isinstance(m, dict):
        errs.append("map is not an object")
    else:
        for key in ("width_m", "height_m", "resolution"):
            if not (is_num(m.get(key)) and m[key] > 0):
                errs.append(f"map.{key} is {m.get(key)!r}, want a positive number")

    if "robot_radius" in doc and not (is_num(doc["robot_radius"]) and doc["robot_radius"] >= 0):
        errs.append(f"robot_radius is {doc['robot_radius']!r}, want a number >= 0")
    if "epsilon" in doc and not (is_num(doc["epsilon"]) and doc["epsilon"] > 0):
        errs.append(f"epsilon is {doc['epsilon']!r}, want a number > 0")

    obstacles = doc.get("obstacles")
    if not isinstance(obstacles, list) or not obstacles:
        errs.append("obstacles is not a non-empty list")
    else:
        for i, ob in enumerate(obstacles):
            where = f"obstacles[{i}]"
            if not isinstance(ob, dict):
                errs.append(f"{where} is not an object")
                continue
            for key in ("contour_points", "dp_vertices"):
                if not is_count(ob.get(key)):
                    errs.append(f"{where}.{key} is {ob.get(key)!r}, want an integer >= 0")
            if not is_num(ob.get("redundant_area_ratio")):
                errs.append(f"{where}.redundant_area_ratio is {ob.get('redundant_area_ratio')!r}, want a number")
            poly = ob.get("polygon")
            if not isinstance(poly, list) or len(poly) < 3:
                errs.append(f"{where}.polygon is not a list of >= 3 points")
            elif not all(isinstance(p, list) and len(p) == 2 and all(is_num(c) for c in p) for p in poly):
                errs.append(f"{where}.polygon has a point that is not [x, y] with finite numbers")
            if len(errs) > 20:
                errs.append("... (stopping)")
                return errs

    mk = doc.get("maklink")
    if not isinstance(mk, dict):
        errs.append("maklink is not an object")
    else:
        lines = mk.get("lines")
        if not isinstance(lines, list) or not lines:
            errs.append("maklink.lines is not a non-empty list")
        for key in ("cells", "nodes", "edges"):
            if not is_count(mk.get(key)):
                errs.append(f"maklink.{key} is {mk.get(key)!r}, want an integer >= 0")
    route = doc.get("route")
    if not isinstance(route, dict):
        errs.append("route is not an object")
    else:
        pts = route.get("points")
        if not isinstance(pts, list) or len(pts) < 2:
            errs.append("route.points is not a list of >= 2 points")
        elif pts[0] != doc.get("start") or pts[-1] != doc.get("goal"):
            errs.append("route.points does not run from start to goal")
        if not (is_num(route.get("length_m")) and route["length_m"] > 0):
            errs.append(f"route.length_m is {route.get('length_m')!r}, want a number > 0")
        if not isinstance(route.get("lines"), list):
            errs.append("route.lines is not a list")

    timing = doc.get("timing_ms")
    if not isinstance(timing, dict):
        errs.append("timing_ms is not an object")
    else:
        for key in ("load", "contours", "approx", "maklink", "route", "total"):
            if not (is_num(timing.get(key)) and timing[key] >= 0):
                errs.append(f"timing_ms.{key} is {timing.get(key)!r}, want a number >= 0")
    return errs


def check_parse_only(doc: object) -> list[str]:
    if not isinstance(doc, dict):
        return ["top level is not an object"]
    return [] if "version" in doc else ["missing key 'version'"]


def main(argv: list[str]) -> int:
    if not argv or argv[0].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    jobs = [(Path(argv[0]), check_plan)]
    rest = argv[1:]
    if rest:
        if rest[0] != "--parse-only":
            print(__doc__, file=sys.stderr)
            return 2
        jobs += [(Path(p), check_parse_only) for p in rest[1:]]

    failed = 0
    for path, check in jobs:
        try:
            doc = json.loads(path.read_text())
            errs = check(doc)
        except (OSError, ValueError) as err:
            errs = [f"cannot read: {err}"]
        if errs:
            failed += 1
            print(f"FAIL {path}: " + "; ".join(errs))
        else:
            extra = f", {len(doc['obstacles'])} obstacles" if check is check_plan else ""
            print(f"ok   {path}{extra}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
