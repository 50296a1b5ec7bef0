#!/usr/bin/env python3
"""Write the malformed map inputs used by .ci/run's bad-input checks into OUTDIR.

Standard library only (PNGs are encoded by hand with zlib/struct, no PIL).
"""

from __future__ import annotations

import struct
import sys
import zlib
from pathlib import Path


def png_gray(width: int, height: int, value: int) -> bytes:
    """An 8-bit greyscale PNG filled with `value` (0 = black = obstacle, 255 = free)."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    raw = b"".join(b"\x00" + bytes([value]) * width for _ in range(height))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / "x.png").write_text("this is not a png\n")
    (out / "one_by_one.png").write_bytes(png_gray(1, 1, 255))
    (out / "all_black.png").write_bytes(png_gray(10, 10, 0))
    (out / "all_white.png").write_bytes(png_gray(10, 10, 255))
    (out / "missing_image.yaml").write_text(
        "image: does_not_exist.pgm\n"
        "resolution: 0.05\n"
        "origin: [0.0, 0.0, 0.0]\n"
        "negate: 0\n"
        "occupied_thresh: 0.65\n"
        "free_thresh: 0.196\n"
    )
    # Header says width 8 but the third row has 5 characters.
    (out / "bad_width.map").write_text(
        "type octile\nheight 4\nwidth 8\nmap\n"
        "........\n"
        "..@@@@..\n"
        ".....\n"
        "........\n"
    )


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: make_bad_inputs.py OUTDIR")
    main(Path(sys.argv[1]))
