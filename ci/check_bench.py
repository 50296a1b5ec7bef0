#!/usr/bin/env python3
"""Check a `gullpath bench` results.json independently of the Rust code.

Usage: check_bench.py RESULTS.json [--same OTHER.json ...]

- Every summary row is recomputed from the raw runs (count, found, certified, success rate,
  min / mean / sample standard deviation of length, mean and median planning time, gap to
  the reference: the exact optimum's certified upper bound in the pixel model) and must match.
- Every run of the method (isoa, paper, soa, exact, also at another ε: isoa@0.2) before
  obstacles are added must be certified, and no certified run of any planner may be shorter
  than the exact lower bound of its map (to 1e-9 relative): no path can beat the truth.
- Every run that claims certification must report a clearance of at least the robot radius.
- With --same, the other results (a rerun, or merged shards) must hold the same runs with
  bit-identical lengths.
Prints one line per check; exits 1 on the first failure.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys

METHOD = {"isoa", "paper", "soa", "exact"}


def fail(msg: str) -> None:
    print(f"FAIL {msg}")
    sys.exit(1)


def close(a, b, tol=1e-9) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return math.isclose(a, b, rel_tol=tol, abs_tol=tol)


def key(r: dict) -> tuple:
    return (r["scenario"], r["phase"], r["query"], r["planner"])


def check(results: dict) -> None:
    radius = {s["name"]: s["robot_radius"] for s in results["scenarios"]}
    # Gaps are against the exact optimum's upper bound in the pixel model (the c-space optimum
    # only where there is no exact bracket); no certified path may be below the exact lower bound.
    refs = {(r["scenario"], r["map"], r["query"]): r.get("exact_upper_m", r.get("visibility_optimum_m")) for r in results["references"]}
    lower = {(r["scenario"], r["map"], r["query"]): r.get("exact_lower_m") for r in results["references"]}
    ref_map = {"plan": "original", "replan": "updated", "scratch": "updated"}
    groups: dict[tuple, list[dict]] = {}
    for run in results["runs"]:
        groups.setdefault(key(run), []).append(run)
        if run["certified"] and run["min_clearance_m"] < radius[run["scenario"]]:
            fail(f"{key(run)} run {run['run']}: certified with clearance {run['min_clearance_m']}")
        low = lower.get((run["scenario"], ref_map[run["phase"]], run["query"]))
        if run["certified"] and low is not None and run["length_m"] < low * (1 - 1e-9):
            fail(f"{key(run)} run {run['run']}: {run['length_m']} m below the exact lower bound {low} m")
        if run["phase"] == "plan" and run["planner"].split("@")[0] in METHOD:
            if not run["certified"]:
                fail(f"{key(run)} run {run['run']}: the method's path is not certified ({run.get('failure')})")
    rows = {key(r): r for r in results["rows"]}
    if set(rows) != set(groups):
        fail(f"rows {sorted(set(rows) ^ set(groups))} do not match the runs")
    for k, runs in groups.items():
        row = rows[k]
        lengths = [r["length_m"] for r in runs if r.get("length_m") is not None]
        times = [r["plan_ms"] for r in runs]
        ref = refs.get((k[0], ref_map[k[1]], k[2]))
        expect = {
            "runs": len(runs),
            "found": len(lengths),
            "certified": sum(r["certified"] for r in runs),
        }
        for name, value in expect.items():
            if row[name] != value:
                fail(f"{k}: {name} {row[name]} != {value}")
        if not close(row["success_rate"], expect["certified"] / len(runs)):
            fail(f"{k}: success rate")
        if lengths:
            mean = statistics.fmean(lengths)
            std = statistics.stdev(lengths) if len(lengths) > 1 else 0.0
            for name, value in [("length_min_m", min(lengths)), ("length_mean_m", mean)]:
                if not close(row.get(name), value):
                    fail(f"{k}: {name} {row.get(name)} != {value}")
            if not close(row.get("length_std_m"), std, 1e-6):
                fail(f"{k}: std {row.get('length_std_m')} != {std}")
            if ref is not None and not close(row.get("gap_mean_percent"), (mean / ref - 1) * 100, 1e-6):
                fail(f"{k}: gap {row.get('gap_mean_percent')} != {(mean / ref - 1) * 100}")
        if not close(row["plan_ms_median"], statistics.median(times), 1e-9):
            fail(f"{k}: median time {row['plan_ms_median']} != {statistics.median(times)}")
        if not close(row["plan_ms_mean"], statistics.fmean(times), 1e-9):
            fail(f"{k}: mean time")
    print(f"ok   {len(results['runs'])} runs, {len(rows)} rows recomputed; the method certified, no path below the exact lower bound")


def lengths(results: dict) -> list:
    return [(r["scenario"], r["phase"], r["query"], r["planner"], r["run"], r.get("length_m")) for r in results["runs"]]


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results")
    parser.add_argument("--same", nargs="*", default=[])
    args = parser.parse_args(argv)
    results = json.load(open(args.results))
    check(results)
    for other in args.same:
        o = json.load(open(other))
        check(o)
        if lengths(o) != lengths(results):
            diff = [(a, b) for a, b in zip(lengths(results), lengths(o)) if a != b][:3]
            fail(f"{other}: other lengths than {args.results}: {diff}")
        print(f"ok   {other}: the same {len(o['runs'])} runs, bit-identical lengths")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
