#!/usr/bin/env bash
# stage_shots.sh [GULLPATH] [OUT_DIR]
#
# One screenshot of each tab of the default recording in the real Rerun viewer, for the docs:
# OUT_DIR/viewer_stage_K.png for the stage tabs K = 0 (map & contours), 2 (DP/mDP), 2c
# (c-space), 3 (Maklink), 4 (route & corridors), 5 (optimiser, on `iteration`), 6 (trajectory,
# on `arc_length_mm`), and OUT_DIR/viewer_overview.png.
#
# For each tab, `GULLPATH_BLUEPRINT_TAB=K gullpath` writes a copy of the default recording whose
# blueprint has tab K active (its timeline in the time panel, the side panels collapsed), and
# ci/viewer_shot.sh takes the screenshot (3200x2000), which is then halved to 1600x1000 and
# reduced to 256 colours with Pillow from viewer_shot's rerun-sdk venv (~150-250 KB each).
#
# GULLPATH defaults to target/release/gullpath (or $CARGO_TARGET_DIR/release/gullpath), OUT_DIR
# to docs/figures. Takes ~40 s per tab here (2 cores, lavapipe). Exits 1 if a screenshot fails
# or viewer_shot.sh skipped (this machine cannot run the viewer).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN=${1:-${CARGO_TARGET_DIR:-$ROOT/target}/release/gullpath}
OUT=${2:-$ROOT/docs/figures}
[[ -x "$BIN" ]] || { echo "stage_shots: no gullpath binary at $BIN" >&2; exit 1; }
BIN=$(cd "$(dirname "$BIN")" && pwd)/$(basename "$BIN")
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
VENV=${RERUN_VENV:-${TMPDIR:-/tmp}/gullpath-rerun-venv-0.36.3}
WORK=$(mktemp -d "${TMPDIR:-/tmp}/stage_shots.XXXXXX")
trap 'rm -rf "$WORK"' EXIT

TABS=(${STAGE_SHOTS_TABS:-overview 0 2 2c 3 4 5 6})
for k in "${TABS[@]}"; do
    t0=$SECONDS
    mkdir -p "$WORK/$k"
    (cd "$WORK/$k" && GULLPATH_BLUEPRINT_TAB=$k "$BIN" >/dev/null)
    out=$(bash "$ROOT/ci/viewer_shot.sh" "$WORK/$k/recordings/default.rrd" "$WORK/$k.png" 2>&1) || {
        echo "$out" >&2; echo "stage_shots: tab $k: viewer_shot failed" >&2; exit 1; }
    [[ -s "$WORK/$k.png" ]] || { echo "$out"; echo "stage_shots: tab $k: no screenshot" >&2; exit 1; }
    name=viewer_stage_$k.png
    [[ $k == overview ]] && name=viewer_overview.png
    "$VENV/bin/python" - "$WORK/$k.png" "$OUT/$name" <<'EOF'
import sys
from PIL import Image
im = Image.open(sys.argv[1]).convert("RGB")
im = im.resize((im.width // 2, im.height // 2), Image.Resampling.LANCZOS)
im.quantize(256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(sys.argv[2], optimize=True)
EOF
    echo "stage_shots: $OUT/$name ($(( $(stat -c %s "$OUT/$name") / 1024 )) KB, $((SECONDS - t0)) s)"
done
