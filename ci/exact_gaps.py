#!/usr/bin/env python3
"""Issue 13's table: every query of the given scenarios planned with the default pipeline
(`gullpath plan SCENARIO --query Q --json`), the trajectory against the exact bracket of the
pixel model.

Usage: ci/exact_gaps.py GULLPATH SCENARIO.toml... [-- EXTRA PLAN ARGS]
Prints one line per query and a summary: how many trajectories are within 0.5 % and 2 % of
`reference.exact_upper_m`, and how many are below `exact_lower_m` (must be 0). Exits 1 when a
trajectory is below the lower bound or not certified.
"""
import json
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path


def main() -> int:
    args = sys.argv[1:]
    extra = args[args.index("--") + 1:] if "--" in args else []
    args = args[: args.index("--")] if "--" in args else args
    binary, scenarios = args[0], args[1:]
    rows, bad = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for sc in scenarios:
            n = len(tomllib.load(open(sc, "rb")).get("query", []))
            for q in range(n):
                out = Path(tmp) / "q.json"
                rc = subprocess.run([binary, "plan", sc, "--query", str(q), "--json", str(out), *extra],
                                    capture_output=True).returncode
                d = json.load(open(out)) if out.exists() else {}
                t, r = d.get("trajectory") or {}, d.get("reference") or {}
                lo, up, length = r.get("exact_lower_m"), r.get("exact_upper_m"), t.get("length_m")
                ratio = length / up if (length and up) else float("nan")
                below = lo is not None and length is not None and length < lo * (1 - 1e-9)
                bad += below or not t.get("certified", False) or rc != 0
                rows.append(ratio)
                print(f"{Path(sc).stem:<14} q{q}  exit {rc}  trajectory {length or float('nan'):9.3f} m  "
                      f"exact [{lo or float('nan'):.3f}, {up or float('nan'):.3f}] m  ratio {ratio:.5f}  "
                      f"certified {t.get('certified')}  refine {d.get('timing_ms', {}).get('refine', 0):.1f} ms  "
                      f"tighten {d.get('timing_ms', {}).get('tighten', 0):.3f} ms")
    ok = [x for x in rows if x == x]
    print(f"{len(rows)} queries: {sum(x <= 1.005 for x in ok)} within 0.5 %, {sum(x <= 1.02 for x in ok)} within 2 %, "
          f"worst {max(ok) if ok else float('nan'):.4f}; {bad} below the lower bound, not certified or failed")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
