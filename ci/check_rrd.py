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
The blueprint stored in the file is checked too: a plan recording (plan, route, optimize,
replan) opens on tabs, the overview and one per stage (names starting "0–1", "2" (twice: DP/mDP
and c-space), "3", "4", "5", "6"), a baseline recording on the overview, stages 0–3 and
"baseline", an approx recording on the overview, "0–1" and "2"; every stage tab's 2D view
includes /world/map. Every recording has a name (RecordingInfo:name) and the properties
/__properties/gullpath with command_line and commit.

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
    if path.name.startswith("replan"):
        return "replan"
    return "baseline" if path.name.startswith("base_") else "plan"


# The first word of each tab's name, in order, per kind (None: not checked).
TABS = {
    "plan": ["overview", "0–1", "2", "2", "3", "4", "5", "6"],
    "baseline": ["overview", "0–1", "2", "2", "3", "baseline"],
    "approx": ["overview", "0–1", "2"],
}
TABS["route"] = TABS["optimize"] = TABS["plan"]
TABS["replan"] = TABS["plan"] + ["7–8"]


def columns(store) -> dict[str, dict[str, list]]:
    """Entity path -> {column: values} of a store's non-time columns."""
    import pyarrow as pa

    out: dict[str, dict[str, list]] = {}
    for chunk in store.stream().to_chunks():
        batch = chunk.to_record_batch()
        row = out.setdefault(normalise(chunk.entity_path), {})
        for name, col in zip(batch.schema.names, batch.columns):
            if name.startswith("rerun.") or pa.types.is_timestamp(col.type):
                continue
            try:
                row[name] = col.to_pylist()
            except Exception:  # noqa: BLE001 - a column we do not read
                pass
    return out


def first(values):
    """The first scalar of a column's [[...]] values."""
    while isinstance(values, list):
        if not values:
            return None
        values = values[0]
    return values


def check_blueprint(reader, kind: str) -> list[str]:
    """Problems with the file's blueprint (tabs, their names, the map in every stage view)."""
    expected = TABS.get(kind)
    if expected is None:
        return []
    blueprints = reader.blueprints()
    if not blueprints:
        return ["no blueprint in the file"]
    bp = columns(reader.stream(store=blueprints[-1]).collect())
    tabs = [c for c in bp.values() if first(c.get("ContainerBlueprint:container_kind")) == 1]
    if len(tabs) != 1:
        return [f"{len(tabs)} Tabs containers in the blueprint, expected 1"]
    children = tabs[0].get("ContainerBlueprint:contents", [[]])[0]
    names, problems = [], []
    for child in children:
        c = bp.get(normalise(child), {})
        name = first(c.get("ViewBlueprint:display_name") or c.get("ContainerBlueprint:display_name")) or "?"
        names.append(name.split(" ")[0])
        # The stage's 2D view: the tab itself, or the first view of its container.
        view = normalise(child)
        if child.startswith("/container/") or child.startswith("container/"):
            view = normalise((c.get("ContainerBlueprint:contents") or [[""]])[0][0])
        if names[-1] != "overview":
            query = (bp.get(view + "/ViewContents", {}).get("ViewContents:query") or [[]])[0]
            if "+ /world/map" not in query:
                problems.append(f"tab {name!r} does not include /world/map ({query})")
    if names != expected:
        problems.append(f"tabs {names}, expected {expected}")
    return problems


def check_properties(store) -> list[str]:
    props = {e: c for e, c in columns(store).items() if e.startswith("/__properties")}
    problems = []
    if not first(props.get("/__properties", {}).get("RecordingInfo:name")):
        problems.append("no recording name")
    own = props.get("/__properties/gullpath", {})
    for key in ["command_line", "commit"]:
        if not first(own.get(key)):
            problems.append(f"no property gullpath/{key}")
    return problems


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
    problems = check_blueprint(reader, kind)
    name = None
    for entry in recordings:
        store = reader.stream(store=entry).collect()
        problems += check_properties(store)
        name = first(columns(store).get("/__properties", {}).get("RecordingInfo:name"))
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
    if missing:
        problems.append("missing entities " + ", ".join(missing))
    for timeline in [REQUIRED_TIMELINE, *EXTRA_TIMELINES.get(kind, [])]:
        if timeline not in timelines:
            problems.append(f"no '{timeline}' timeline (timelines: {sorted(timelines)})")

    detail = (
        f"{name!r}: {n_chunks} chunks, {len(data_entities)} entities, "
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
