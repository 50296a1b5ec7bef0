#!/usr/bin/env bash
# viewer_shot.sh RRD PNG [extra rerun args...]
#
# Headless screenshot of a recording in the real Rerun viewer (pip rerun-sdk==0.36.3) under Xvfb
# with Mesa's software Vulkan (lavapipe), then a check that the picture is not blank.
#
#   ci/viewer_shot.sh recordings/default.rrd /tmp/default.png
#   ci/viewer_shot.sh a.rrd shot.png --threads 1 b.rrd   # extra args go to `rerun`, before RRD
#
# Installs what is missing: Debian packages (apt-get; `apt-get update` only when something is
# missing) and the rerun-sdk venv ($RERUN_VENV, else ${TMPDIR:-/tmp}/gullpath-rerun-venv-0.36.3,
# kept as a cache between runs). Picks a free X display, kills its Xvfb on exit, keeps the
# viewer's config/data in a temp dir that is removed on exit.
#
# Exit status: 0 with "viewer_shot: ok: ..." when a non-blank PNG was written;
#              0 with "viewer_shot: skipped: <why>" when this machine cannot run the viewer at
#                all (no apt-get / not root for a missing package, no network to Debian or PyPI);
#              1 with "viewer_shot: FAILED: <why>" when the viewer ran and did not deliver
#                (error or panic in its output, timeout, no PNG, blank image).
# Takes here (2 cores, lavapipe): install 15 s apt (xvfb mesa-vulkan-drivers libvulkan1) + 20 s
# pip, once; then ~10-40 s per screenshot (the viewer; the default recording ~35 s) + 3-9 s check.
# The PNG is 2x the window (3200x2000): the viewer's screenshot mode renders at 2 pixels per point.
# Every screenshot shows the viewer's own toast "Wgpu validation error ... (40000, 40000)" in the
# top right corner (see below); it is harmless.
# Env: RERUN_VENV, VIEWER_SHOT_TIMEOUT (seconds for the viewer, default 240),
#      VIEWER_SHOT_SCREEN (Xvfb screen, default 6600x4200x24, see below),
#      VIEWER_SHOT_LOG (file to keep the viewer's output in). Not blank means: >= 2 % of the
#      pixels off the dominant colour and >= 200 colours in the whole image (UI included), and
#      >= 0.2 % off the dominant colour in the view area (the middle of the window, without the
#      top bars, the time bar and the corner where the viewer's toast sits), so an empty view
#      fails. Thresholds: VIEWER_SHOT_MIN_FRACTION, VIEWER_SHOT_MIN_COLOURS,
#      VIEWER_SHOT_MIN_VIEW_FRACTION.
set -uo pipefail

RERUN_SDK_VERSION=0.36.3
APT_PACKAGES=(xvfb mesa-vulkan-drivers libvulkan1 libgl1-mesa-dri libegl1)

say() { echo "viewer_shot: $*"; }
skip() { say "skipped: $*"; exit 0; }
fail() { say "FAILED: $*" >&2; exit 1; }

if [[ $# -lt 2 ]]; then
    echo "usage: $0 RRD PNG [extra rerun args...]" >&2
    exit 2
fi
RRD=$1
PNG=$2
shift 2
[[ -f "$RRD" ]] || fail "no such recording: $RRD"
RRD=$(cd "$(dirname "$RRD")" && pwd)/$(basename "$RRD")
mkdir -p "$(dirname "$PNG")" || fail "cannot create the directory of $PNG"
PNG=$(cd "$(dirname "$PNG")" && pwd)/$(basename "$PNG")

TIMEOUT=${VIEWER_SHOT_TIMEOUT:-240}
MIN_FRACTION=${VIEWER_SHOT_MIN_FRACTION:-0.02}
MIN_COLOURS=${VIEWER_SHOT_MIN_COLOURS:-200}
MIN_VIEW_FRACTION=${VIEWER_SHOT_MIN_VIEW_FRACTION:-0.002}
# The X screen is larger than the window on purpose: Xvfb puts the pointer in the middle of the
# screen, and the screenshot mode doubles the window to 3200x2000 pixels at (0, 0); on a
# 1600x1000 screen the pointer then hovers over the first view and its tooltip is in the picture.
SCREEN=${VIEWER_SHOT_SCREEN:-6600x4200x24}
TMP_BASE=${TMPDIR:-/tmp}
WORK=$(mktemp -d "$TMP_BASE/viewer_shot.XXXXXX") || fail "mktemp failed"
XVFB_PID=
cleanup() {
    if [[ -n "$XVFB_PID" ]]; then
        kill "$XVFB_PID" 2>/dev/null
        wait "$XVFB_PID" 2>/dev/null
    fi
    rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Everything the viewer or pip would write under $HOME goes to the temp dir.
export XDG_CONFIG_HOME="$WORK/config" XDG_DATA_HOME="$WORK/data" XDG_CACHE_HOME="$WORK/cache"
export XDG_RUNTIME_DIR="$WORK/runtime"
mkdir -p "$XDG_CONFIG_HOME" "$XDG_DATA_HOME" "$XDG_CACHE_HOME" "$XDG_RUNTIME_DIR"
chmod 700 "$XDG_RUNTIME_DIR"
export PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_INPUT=1
export RERUN_ANALYTICS=0  # harmless if unknown; the temp XDG dirs are what keeps $HOME clean

phase_start() { PHASE_T0=$EPOCHREALTIME; }
phase_end() { say "$(awk -v a="$PHASE_T0" -v b="$EPOCHREALTIME" -v n="$1" 'BEGIN { printf "%-7s %6.1f s", n, b - a }') ${2:-}"; }
command -v python3 >/dev/null 2>&1 || skip "no python3 on this machine"

# --- 1. Debian packages -------------------------------------------------------------------
phase_start
missing=()
for p in "${APT_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done
if [[ ${#missing[@]} -gt 0 ]]; then
    command -v apt-get >/dev/null 2>&1 || skip "missing ${missing[*]} and no apt-get"
    SUDO=
    if [[ $(id -u) -ne 0 ]]; then
        if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then SUDO="sudo -n"; else
            skip "missing ${missing[*]} and not root (no passwordless sudo)"
        fi
    fi
    export DEBIAN_FRONTEND=noninteractive
    if ! $SUDO apt-get update -qq >"$WORK/apt.log" 2>&1; then
        tail -3 "$WORK/apt.log"
        skip "apt-get update failed (no network to the Debian mirror?)"
    fi
    if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >>"$WORK/apt.log" 2>&1; then
        tail -5 "$WORK/apt.log"
        skip "apt-get install ${missing[*]} failed"
    fi
    phase_end apt "(installed ${missing[*]})"
else
    phase_end apt "(all present)"
fi
command -v Xvfb >/dev/null 2>&1 || fail "Xvfb not found after installing xvfb"

# --- 2. rerun-sdk venv --------------------------------------------------------------------
phase_start
VENV=${RERUN_VENV:-$TMP_BASE/gullpath-rerun-venv-$RERUN_SDK_VERSION}
RERUN="$VENV/bin/rerun"
have_rerun() { [[ -x "$RERUN" ]] && "$RERUN" --version 2>/dev/null | grep -q "$RERUN_SDK_VERSION"; }
if have_rerun; then
    phase_end venv "($VENV, rerun-sdk $RERUN_SDK_VERSION present)"
else
    if [[ ! -x "$VENV/bin/pip" ]]; then
        python3 -m venv "$VENV" >"$WORK/venv.log" 2>&1 || {
            tail -3 "$WORK/venv.log"; skip "python3 -m venv $VENV failed"; }
    fi
    if ! "$VENV/bin/pip" install --quiet "rerun-sdk==$RERUN_SDK_VERSION" >"$WORK/pip.log" 2>&1; then
        tail -3 "$WORK/pip.log"
        skip "pip install rerun-sdk==$RERUN_SDK_VERSION failed (no network to PyPI?)"
    fi
    have_rerun || fail "$RERUN --version does not report $RERUN_SDK_VERSION after pip install"
    phase_end venv "(installed rerun-sdk $RERUN_SDK_VERSION into $VENV)"
fi

# --- 3. the recording is one ------------------------------------------------------------------
# The viewer shows its welcome screen, and logs nothing, for a file that is not an .rrd; and
# `rerun rrd verify` passes such a file as "0 files verified". So: the magic, then verify.
phase_start
[[ $(head -c 4 "$RRD") == RRF2 ]] || fail "$RRD is not an .rrd file (no RRF2 header)"
if ! "$RERUN" rrd verify "$RRD" >"$WORK/verify.log" 2>&1 ||
    ! grep -q '^1 file verified without error' "$WORK/verify.log"; then
    grep -v '^ \|^$' "$WORK/verify.log" | tail -3 >&2
    fail "rerun rrd verify $RRD failed"
fi
phase_end verify

# --- 4. Xvfb on a free display --------------------------------------------------------------
phase_start
DISP=
for n in $(seq 99 1 160); do
    [[ -e /tmp/.X$n-lock || -e /tmp/.X11-unix/X$n ]] && continue
    Xvfb ":$n" -screen 0 "$SCREEN"  -nolisten tcp -extension Composite >"$WORK/xvfb.log" 2>&1 &
    XVFB_PID=$!
    # Ours once the lock file names our Xvfb (another script may be starting one on :$n too).
    ours() { [[ -S /tmp/.X11-unix/X$n ]] && [[ $(tr -dc 0-9 </tmp/.X$n-lock 2>/dev/null) == "$XVFB_PID" ]]; }
    for _ in $(seq 1 100); do   # up to 10 s
        ours && break
        kill -0 "$XVFB_PID" 2>/dev/null || break
        sleep 0.1
    done
    if ours && kill -0 "$XVFB_PID" 2>/dev/null; then
        DISP=:$n
        break
    fi
    kill "$XVFB_PID" 2>/dev/null; wait "$XVFB_PID" 2>/dev/null; XVFB_PID=
done
[[ -n "$DISP" ]] || { tail -5 "$WORK/xvfb.log"; fail "could not start Xvfb on any display :99..:160"; }
export DISPLAY=$DISP
unset WAYLAND_DISPLAY
phase_end xvfb "(DISPLAY=$DISP)"

# --- 5. the screenshot --------------------------------------------------------------------
# --port 0: a free gRPC port of its own (the default 9876 collides with any other viewer:
# "Address already in use", even with --new when two start at once); --bind 127.0.0.1: loopback.
phase_start
rm -f "$PNG"
LOG="$WORK/viewer.log"
# TMPDIR=$WORK: the viewer makes a rerun-data-XXXXXX dir there and does not remove it.
TMPDIR="$WORK" timeout --kill-after=10 "$TIMEOUT" \
    "$RERUN" --port 0 --bind 127.0.0.1 --window-size 1600x1000 --screenshot-to "$PNG" "$@" "$RRD" \
    >"$LOG" 2>&1 </dev/null
rc=$?
phase_end viewer "(exit $rc)"
[[ -n "${VIEWER_SHOT_LOG:-}" ]] && cp "$LOG" "$VIEWER_SHOT_LOG"
if [[ $rc -eq 124 || $rc -eq 137 ]]; then
    tail -20 "$LOG" >&2; fail "viewer timed out after $TIMEOUT s"
fi
# What 0.36.3 prints on every good run here, and is not a failure:
#  - `ERROR ... Wgpu validation error ... In Surface::configure ... Requested was (40000, 40000),
#    maximum extent ... 16384`: --screenshot-to asks for a 2x window before the first frame knows
#    the real size; the next frames are fine (the same error shows as a toast, top right).
#  - `thread 'main' panicked at 'Failed to take store hub from the Viewer'` after
#    `Screenshot saved to ...`: how the viewer quits after the screenshot (hence exit code 102).
# Any other ERROR line or panic is a failure.
errors=$(python3 - "$LOG" <<'EOF'
import re, sys
text = re.sub(r"\x1b\[[0-9;]*m", "", open(sys.argv[1], errors="replace").read())
records, cur = [], []
for line in text.splitlines():
    if re.match(r"\d{4}-\d\d-\d\dT\S+\s+[A-Z]+\s", line) or line.startswith("thread '"):
        if cur:
            records.append("\n".join(cur))
        cur = [line]
    else:
        cur.append(line)
if cur:
    records.append("\n".join(cur))
saved = False
for r in records:
    first = r.splitlines()[0]
    if "Screenshot saved to" in first:
        saved = True
    is_error = re.match(r"\S+\s+ERROR\s", first) or "panicked" in r or "Segmentation fault" in r
    if not is_error:
        continue
    if "Surface::configure" in r and "maximum supported texture size" in r:
        continue
    if saved and "panicked at 'Failed to take store hub from the Viewer'" in first:
        continue
    print(" | ".join(l.strip() for l in r.splitlines()[:4] if l.strip())[:400])
EOF
)
if [[ -n "$errors" ]]; then
    echo "$errors" | head -10 >&2
    fail "the viewer reported an error (exit $rc): $(echo "$errors" | head -1 | cut -c1-200)"
fi
if [[ $rc -ne 102 && $rc -ne 0 ]]; then
    tail -20 "$LOG" >&2; fail "viewer exited $rc"
fi
[[ -s "$PNG" ]] || { tail -20 "$LOG" >&2; fail "no PNG written to $PNG (viewer exit $rc)"; }

# --- 6. not blank: decode the PNG with the standard library only ---------------------------
phase_start
verdict=$(python3 - "$PNG" "$MIN_FRACTION" "$MIN_COLOURS" "$MIN_VIEW_FRACTION" <<'EOF'
import collections, struct, sys, zlib

path, min_frac, min_colours, min_content = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
data = open(path, "rb").read()
if data[:8] != b"\x89PNG\r\n\x1a\n":
    print("BAD not a PNG file"); sys.exit()
pos, idat, ihdr = 8, [], None
while pos + 8 <= len(data):
    (length,) = struct.unpack(">I", data[pos:pos + 4])
    kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
    pos += 12 + length
    if kind == b"IHDR":
        ihdr = struct.unpack(">IIBBBBB", body)
    elif kind == b"IDAT":
        idat.append(body)
    elif kind == b"IEND":
        break
if ihdr is None or not idat:
    print("BAD PNG without IHDR/IDAT"); sys.exit()
w, h, depth, ctype, _, _, interlace = ihdr
channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(ctype)
if depth != 8 or channels is None or interlace:
    print(f"BAD unsupported PNG (bit depth {depth}, colour type {ctype}, interlace {interlace})"); sys.exit()
try:
    raw = zlib.decompress(b"".join(idat))
except zlib.error as e:
    print(f"BAD corrupt image data: {e}"); sys.exit()
bpp = channels
stride = w * bpp
if len(raw) != h * (stride + 1):
    print(f"BAD truncated image data ({len(raw)} bytes for {w}x{h})"); sys.exit()

def unfilter(f, line, prev):
    if f == 0:
        return line
    if f == 1:
        for i in range(bpp, stride):
            line[i] = (line[i] + line[i - bpp]) & 255
    elif f == 2:
        return bytearray(map(lambda a, b: (a + b) & 255, line, prev))
    elif f == 3:
        for i in range(bpp):
            line[i] = (line[i] + (prev[i] >> 1)) & 255
        for i in range(bpp, stride):
            line[i] = (line[i] + ((line[i - bpp] + prev[i]) >> 1)) & 255
    elif f == 4:
        for i in range(bpp):
            line[i] = (line[i] + prev[i]) & 255
        for i in range(bpp, stride):
            a, b, c = line[i - bpp], prev[i], prev[i - bpp]
            pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    else:
        raise ValueError(f"unknown PNG filter {f}")
    return line

# The view area: without the top bar/tab bar, the bottom time bar, the side margins and the
# top-right notification corner (the viewer's screenshot mode always raises a toast there).
x0, x1, y0, y1 = int(0.05 * w), int(0.95 * w), int(0.20 * h), int(0.92 * h)
full, content = collections.Counter(), collections.Counter()
prev = bytearray(stride)
for y in range(h):
    o = y * (stride + 1)
    try:
        line = unfilter(raw[o], bytearray(raw[o + 1:o + 1 + stride]), prev)
    except ValueError as e:
        print(f"BAD {e} in row {y}"); sys.exit()
    prev = line
    if channels == 4:
        px = memoryview(line).cast("I")
        full.update(px)
        if y0 <= y < y1:
            content.update(px[x0:x1])
    else:
        px = [bytes(line[i:i + channels]) for i in range(0, stride, channels)]
        full.update(px)
        if y0 <= y < y1:
            content.update(px[x0:x1])

def stats(c):
    n = sum(c.values())
    dom, nd = c.most_common(1)[0]
    return 1 - nd / n, len(c)

frac, ncol = stats(full)
cfrac, cncol = stats(content)
ok = frac >= min_frac and ncol >= min_colours and cfrac >= min_content
print(("OK" if ok else "BLANK") + f" {w}x{h}: {ncol} colours, {100 * frac:.1f} % of pixels off the "
      f"dominant colour; view area: {cncol} colours, {100 * cfrac:.2f} % off its dominant colour")
EOF
)
phase_end check
case "$verdict" in
    OK*) say "ok: $PNG: ${verdict#OK }" ;;
    BLANK*) fail "blank image $PNG: ${verdict#BLANK } (need >= $MIN_FRACTION off, >= $MIN_COLOURS colours, view area >= $MIN_VIEW_FRACTION off)" ;;
    *) fail "cannot read $PNG: ${verdict#BAD }" ;;
esac
