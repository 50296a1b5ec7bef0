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

    errs += check_optimized(doc)
    errs += check_trajectory(doc)

    timing = doc.get("timing_ms")
    if not isinstance(timing, dict):
        errs.append("timing_ms is not an object")
    else:
        for key in ("load", "contours", "approx", "maklink", "route", "optimize", "smooth", "certify", "total"):
            if not (is_num(timing.get(key)) and timing[key] >= 0):
                errs.append(f"timing_ms.{key} is {timing.get(key)!r}, want a number >= 0")
    return errs


def polyline_length(pts: list) -> float:
    return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))


def check_optimized(doc: dict) -> list[str]:
    """Stage 5: a path from start to goal whose length matches its points, never below the
    exact optimum of its corridor nor below the visibility-graph optimum (that would mean a
    collision), with a non-increasing convergence curve ending at the result."""
    errs: list[str] = []
    o = doc.get("optimized")
    if not isinstance(o, dict):
        return ["optimized is not an object"]
    pts = o.get("points")
    if not isinstance(pts, list) or len(pts) < 2:
        return ["optimized.points is not a list of >= 2 points"]
    if pts[0] != doc.get("start") or pts[-1] != doc.get("goal"):
        errs.append("optimized.points does not run from start to goal")
    length = o.get("length_m")
    optimum = o.get("corridor_optimum_m")
    if not (is_num(length) and is_num(optimum)):
        return errs + ["optimized.length_m / corridor_optimum_m are not numbers"]
    if abs(polyline_length(pts) - length) > 1e-6:
        errs.append(f"optimized.length_m {length} is not the length of its points {polyline_length(pts)}")
    if length < optimum - 1e-9:
        errs.append(f"optimized.length_m {length} is below its corridor optimum {optimum}")
    vis = (doc.get("reference") or {}).get("visibility_optimum_m")
    if not is_num(vis):
        errs.append("reference.visibility_optimum_m is missing")
    elif length < vis * (1 - 1e-9):
        errs.append(f"optimized.length_m {length} is below the visibility-graph optimum {vis}")
    if o.get("optimizer") not in ("isoa", "soa", "exact"):
        errs.append(f"optimized.optimizer is {o.get('optimizer')!r}")
    curve = o.get("best_per_iteration")
    if not isinstance(curve, list) or not all(is_num(v) for v in curve):
        errs.append("optimized.best_per_iteration is not a list of numbers")
    elif curve:
        if any(b > a + 1e-12 for a, b in zip(curve, curve[1:])):
            errs.append("optimized.best_per_iteration increases")
        if abs(curve[-1] - length) > 1e-6:
            errs.append(f"optimized.best_per_iteration ends at {curve[-1]}, not at length_m {length}")
    corridors = o.get("corridors")
    if not isinstance(corridors, list) or not corridors:
        errs.append("optimized.corridors is not a non-empty list")
    elif any(c.get("length_m", 0) < length - 1e-9 for c in corridors
             if isinstance(c, dict) and "left_out_at_m" not in c):
        errs.append("optimized is not the shortest of its corridors")
    # A corridor left out unoptimised must have had an exact optimum no shorter than the
    # length in hand then, and that no shorter than the result.
    for c in corridors if isinstance(corridors, list) else []:
        if isinstance(c, dict) and "left_out_at_m" in c:
            at, opt = c.get("left_out_at_m"), c.get("corridor_optimum_m")
            if not (is_num(at) and is_num(opt) and opt >= at and at >= length - 1e-9):
                errs.append(f"corridor {c.get('corridor')} was left out without cause ({opt} vs {at})")
    return errs


def check_trajectory(doc: dict) -> list[str]:
    """Stage 6: dense points from start to goal (<= 0.1 m apart), a length that matches them,
    a certified clearance >= R, and a curvature within the limit."""
    t = doc.get("trajectory")
    if not isinstance(t, dict):
        return ["trajectory is not an object"]
    errs: list[str] = []
    pts = t.get("points")
    if not isinstance(pts, list) or len(pts) < 2:
        return ["trajectory.points is not a list of >= 2 points"]
    if pts[0] != doc.get("start") or pts[-1] != doc.get("goal"):
        errs.append("trajectory.points does not run from start to goal")
    gaps = [math.dist(a, b) for a, b in zip(pts, pts[1:])]
    if max(gaps) > 0.1 + 1e-9:
        errs.append(f"trajectory.points up to {max(gaps)} m apart (design: <= 0.1)")
    length = t.get("length_m")
    if not is_num(length) or abs(polyline_length(pts) - length) > 0.01 * length:
        errs.append(f"trajectory.length_m {length} does not match its points ({polyline_length(pts)})")
    keys = ("max_curvature", "max_curvature_limit", "min_clearance_m") if t.get("smoothed", True) else ("min_clearance_m",)
    for key in keys:
        if not is_num(t.get(key)):
            errs.append(f"trajectory.{key} is {t.get(key)!r}, want a number")
    if is_num(t.get("max_curvature")) and is_num(t.get("max_curvature_limit")):
        if t["max_curvature"] > t["max_curvature_limit"] + 1e-9:
            errs.append("trajectory.max_curvature exceeds its limit")
    if t.get("certified") is not True:
        errs.append("trajectory is not certified")
    r = doc.get("robot_radius")
    if is_num(t.get("min_clearance_m")) and is_num(r) and t["min_clearance_m"] < r:
        errs.append(f"trajectory.min_clearance_m {t['min_clearance_m']} < robot_radius {r}")
    if not isinstance(t.get("fallbacks"), list):
        errs.append("trajectory.fallbacks is not a list")
    return errs


def check_parse_only(doc: object) -> list[str]:
    if not isinstance(doc, dict):
        return ["top level is not an object"]
    return [] if "version" in doc else ["missing key 'version'"]


def check_baseline(doc: object) -> list[str]:
    """A `plan --planner P` report: the planner's section, its certified polyline from start
    to goal, the reference, and timings."""
    if not isinstance(doc, dict):
        return ["top level is not an object"]
    errs: list[str] = []
    b = doc.get("baseline")
    if not isinstance(b, dict) or doc.get("planner") != b.get("planner"):
        return ["baseline section missing or planner mismatch"]
    if b.get("found") is not True:
        errs.append("baseline found no path")
    for key in ("prepare_ms", "plan_ms"):
        if not (is_num(b.get(key)) and b[key] >= 0):
            errs.append(f"baseline.{key} is {b.get(key)!r}")
    if not is_count(b.get("work")) or not is_count(b.get("visited")):
        errs.append("baseline.work / visited are not counts")
    errs += check_trajectory(doc)
    for key in ("load", "plan", "total"):
        if not (is_num((doc.get("timing_ms") or {}).get(key))):
            errs.append(f"timing_ms.{key} missing")
    if not is_num((doc.get("reference") or {}).get("visibility_optimum_m")):
        errs.append("reference.visibility_optimum_m missing")
    return errs


def main(argv: list[str]) -> int:
    if argv and argv[0] == "--baseline":
        failed = 0
        for p in argv[1:]:
            errs = check_baseline(json.loads(Path(p).read_text()))
            print(("FAIL " if errs else "ok   ") + p + (": " + "; ".join(errs) if errs else " (baseline)"))
            failed += bool(errs)
        return 1 if failed else 0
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
