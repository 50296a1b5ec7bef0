#!/usr/bin/env python3
"""Check gullpath .rrd recordings with the real rerun-sdk (0.36.3) Python reader.

Usage: check_rrd.py [--expect plan|route|optimize|replan|approx|baseline|compare|auto] [--name P] FILE...

With --expect baseline, --name gives the planner whose world/baselines/{name}/path and
.../visited must be present. With --expect compare (a `gullpath compare` recording), --name
gives the planners, comma-separated, each of which must have world/planners/{name}/path and
.../visited (with "@" and "." in a name spelled "_").

For each file: read every recording store in it with
`rerun.experimental.RrdReader(path).stream(store=...).collect()`, list
`{chunk.entity_path for chunk in store.stream().to_chunks()}` and the chunks'
`timeline_names`, and assert that the expected entity paths and the `stage`
timeline are present. Entity paths are normalised to a single leading slash; a
required path counts as present if it, or any path below it, holds data.

With --expect auto (the default) a file whose name contains "approx" is checked
as an approx recording, one whose name starts with "base_" as a baseline recording, one
whose name starts with "compare" as a compare recording,
anything else as a plan/default recording.
Prints one line per file; exits 1 if any file fails.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REQUIRED = {
    "plan": [
        "/world/map",
        "/log",
        "/world/contours/0",
        "/world/dp/0",
        "/world/mdp/0",
        "/world/cspace/0",
        "/world/maklink/lines",
        "/world/maklink/cells",
        "/world/maklink/graph",
    ],
    "route": [
        "/world/map",
        "/log",
        "/world/mdp/0",
        "/world/cspace/0",
        "/world/maklink/lines",
        "/world/route",
        "/world/route/corridor_optimum",
        "/world/reference",
        "/world/start",
        "/world/goal",
    ],
    "optimize": [
        "/world/route",
        "/world/reference",
        "/world/optimize/population",
        "/world/optimize/best",
        "/world/optimized",
        "/plots/optimize/best_length",
        "/plots/optimize/corridor_optimum",
        "/plots/optimize/compare",
        "/world/optimize/compare",
        "/world/trajectory",
        "/world/trajectory/control_points",
        "/world/trajectory/bounds",
        "/plots/trajectory/curvature",
    ],
    "replan": [
        "/world/maklink/lines",
        "/world/route",
        "/world/added_obstacles",
        "/log",
    ],
    "baseline": [
        "/world/map",
        "/world/cspace/0",
        "/world/start",
        "/world/goal",
        "/log",
    ],
    "approx": [
        "/world/map",
        "/world/mdp/0",
        "/log",
    ],
    "compare": [
        "/world/map",
        "/world/cspace/0",
        "/world/start",
        "/world/goal",
        "/summary",
        "/log",
    ],
}
REQUIRED_TIMELINE = "stage"
# Extra timelines a kind needs (stage 5 logs its populations per optimiser iteration).
EXTRA_TIMELINES = {"optimize": ["iteration", "arc_length_mm"]}


def normalise(path: str) -> str:
    return "/" + str(path).strip("/")


def present(required: str, entities: set[str]) -> bool:
    return any(e == required or e.startswith(required + "/") for e in entities)


def expected_kind(path: Path, expect: str) -> str:
    if expect != "auto":
        return expect
    if "approx" in path.name:
        return "approx"
    if path.name.startswith("compare"):
        return "compare"
    return "baseline" if path.name.startswith("base_") else "plan"


def check_file(path: Path, kind: str) -> tuple[bool, str]:
    from rerun.experimental import RrdReader

    if not path.is_file():
        return False, "no such file"
    reader = RrdReader(path)
    recordings = reader.recordings()
    if not recordings:
        return False, "no recording store in file"

    entities: set[str] = set()
    timelines: set[str] = set()
    n_chunks = 0
    for entry in recordings:
        store = reader.stream(store=entry).collect()
        for chunk in store.stream().to_chunks():
            n_chunks += 1
            if chunk.is_empty:
                continue
            entities.add(normalise(chunk.entity_path))
            timelines.update(chunk.timeline_names)
        # The schema's index columns are the store's timelines; cheap once collected.
        timelines.update(col.name for col in store.schema().index_columns())

    # /__properties holds recording metadata, not logged data.
    data_entities = {e for e in entities if not e.startswith("/__")}
    missing = [r for r in REQUIRED[kind] if not present(r, data_entities)]
    problems = []
    if missing:
        problems.append("missing entities " + ", ".join(missing))
    for timeline in [REQUIRED_TIMELINE, *EXTRA_TIMELINES.get(kind, [])]:
        if timeline not in timelines:
            problems.append(f"no '{timeline}' timeline (timelines: {sorted(timelines)})")

    detail = (
        f"{n_chunks} chunks, {len(data_entities)} entities, "
        f"{len(recordings)} recording(s), timelines {sorted(timelines)}"
    )
    if problems:
        return False, detail + "; " + "; ".join(problems)
    return True, detail


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--expect", choices=["plan", "route", "optimize", "replan", "approx", "baseline", "compare", "auto"], default="auto")
    parser.add_argument("--name", default=None)
    parser.add_argument("files", nargs="+", type=Path)
    args = parser.parse_args(argv)

    try:
        import rerun
        from rerun.experimental import RrdReader  # noqa: F401
    except ImportError as err:
        print(f"check_rrd: cannot import rerun.experimental.RrdReader ({err}); install rerun-sdk==0.36.3", file=sys.stderr)
        return 1
    version = getattr(rerun, "__version__", "?")
    if version != "0.36.3":
        print(f"check_rrd: warning: rerun-sdk {version} installed, this checker targets 0.36.3", file=sys.stderr)

    failed = 0
    if args.expect == "baseline" and args.name:
        REQUIRED["baseline"] = REQUIRED["baseline"] + [
            f"/world/baselines/{args.name}/path",
            f"/world/baselines/{args.name}/visited",
        ]
    if args.expect == "compare" and args.name:
        for name in args.name.split(","):
            part = "".join(c if c.isalnum() or c == "-" else "_" for c in name)
            REQUIRED["compare"] += [f"/world/planners/{part}/path", f"/world/planners/{part}/visited"]
    for path in args.files:
        kind = expected_kind(path, args.expect)
        try:
            ok, detail = check_file(path, kind)
        except Exception as err:  # a reader error is a failed check, not a crash
            ok, detail = False, f"cannot read: {type(err).__name__}: {err}"
        print(f"{'ok  ' if ok else 'FAIL'} {path} [{kind}]: {detail}")
        failed += not ok

    if failed:
        print(f"check_rrd: {failed} of {len(args.files)} file(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
