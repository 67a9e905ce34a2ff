#!/usr/bin/env python3
"""Writes the two 8-bit maps of this scene (no dependencies beyond the standard library):

* `height.png`: 64x64 grey, h(u, v) = 0.5 + 0.5 sin(2 pi 4u) sin(2 pi 4v) (4 x 4 smooth domes and
  dimples, seamless under `repeat`), code round(255 h).
* `tiles.png`: 64x64 RGB tangent-space normal map of 4 x 4 square tiles with bevelled edges: a
  flat top (normal (0, 0, 1)) and, within 3 texels of a tile's edge, a bevel whose normal leans
  30 degrees away from the tile centre; codes round(255 (n + 1) / 2).

Texel (x, y) covers u in [x/64, (x+1)/64) and v in [y/64, (y+1)/64), row 0 first in the file,
which is how Mitsuba 3's and manylight's `bitmap` map uv to texels.

    python3 make_maps.py        (from scenes/bumpmap/)
"""
import math, struct, zlib

N = 64


def png(path, width, height, channels, rows):
    """An 8-bit grey (1 channel) or RGB (3) PNG from rows of byte values."""
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(kind, data):
        c = kind + data
        return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)

    colour = {1: 0, 3: 2}[channels]
    ihdr = struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def code(x):
    return max(0, min(255, int(round(255.0 * x))))


def height():
    rows = []
    for y in range(N):
        v = (y + 0.5) / N
        rows.append([code(0.5 + 0.5 * math.sin(2 * math.pi * 4 * (x + 0.5) / N)
                          * math.sin(2 * math.pi * 4 * v)) for x in range(N)])
    png("height.png", N, N, 1, rows)


def tiles():
    tile, bevel, lean = N // 4, 3, math.radians(30.0)
    rows = []
    for y in range(N):
        row = []
        for x in range(N):
            tx, ty = x % tile, y % tile
            # Distance in texels to the nearest edge along each axis, and the outward side.
            dx = min(tx, tile - 1 - tx)
            dy = min(ty, tile - 1 - ty)
            sx = -1.0 if tx < tile / 2 else 1.0
            sy = -1.0 if ty < tile / 2 else 1.0
            if min(dx, dy) >= bevel:
                n = (0.0, 0.0, 1.0)
            elif dx <= dy:
                n = (sx * math.sin(lean), 0.0, math.cos(lean))
            else:
                n = (0.0, sy * math.sin(lean), math.cos(lean))
            row += [code((c + 1.0) / 2.0) for c in n]
        rows.append(row)
    png("tiles.png", N, N, 3, rows)


if __name__ == "__main__":
    height()
    tiles()
