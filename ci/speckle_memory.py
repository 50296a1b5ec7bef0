#!/usr/bin/env python3
"""The whole plan on an 8000 x 8000 px speckled map (issue 14): the peak resident memory
must stay at most --max-gb GB (10^9 bytes, the issue's unit). Prints the wall time and the peak beside the plan's summary.

The map: random 0.4 % speckle (a pixel is an obstacle where a byte of
random.Random(8000).randbytes is 0), R = 0.05 m at 0.05 m/px, from (2, 2) to (398, 397) m.

    python3 ci/speckle_memory.py target/release/gullpath [--size 8000] [--max-gb 1.0]
"""
import argparse
import os
import random
import resource
import subprocess
import sys
import tempfile
import time


def write_speckle(path, size, seed):
    data = random.Random(seed).randbytes(size * size)
    pixels = data.translate(bytes([0] + [255] * 255))
    with open(path, "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (size, size))
        f.write(pixels)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--size", type=int, default=8000)
    ap.add_argument("--max-gb", type=float, default=1.0)
    ap.add_argument("--map", help="write the map here and keep it (default: a temp file)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = args.map or os.path.join(tmp, "speckle%d.pgm" % args.size)
        write_speckle(path, args.size, args.size)
        far = args.size * 0.05
        cmd = [args.binary, "plan", path, "--resolution", "0.05", "--robot-radius", "0.05",
               "--start", "2,2", "--goal", "%g,%g" % (far - 2, far - 3), "--reference", "off"]
        print("+", " ".join(cmd), flush=True)
        t0 = time.monotonic()
        done = subprocess.run(cmd, capture_output=True, text=True)
        wall = time.monotonic() - t0
    # ru_maxrss of the children is in KiB on Linux; only one child ran.
    peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    sys.stdout.write(done.stdout)
    if done.returncode != 0:
        sys.stderr.write(done.stderr)
        sys.exit("FAIL the plan exited %d" % done.returncode)
    if "certified" not in done.stdout.splitlines()[-1]:
        sys.exit("FAIL the trajectory is not certified")
    limit_kib = args.max_gb * 1e9 / 1024
    verdict = "ok  " if peak_kib <= limit_kib else "FAIL"
    print("%s %d² px speckle: whole plan %.1f s, peak RSS %d KiB (%.3f GB, limit %.2f GB)"
          % (verdict, args.size, wall, peak_kib, peak_kib * 1024 / 1e9, args.max_gb))
    if verdict == "FAIL":
        sys.exit(1)


if __name__ == "__main__":
    main()
