#!/usr/bin/env python3
"""A labelled side-by-side strip of images (linear EXR, tone-mapped to sRGB) as one PNG.

    python3 scripts/side_by_side.py OUT.png IMAGE.exr:label ... [--exposure 0]

Reads EXR with the `mitsuba` wheel (scalar_rgb variant) and writes the PNG with it too; each
panel is scaled up 2x (nearest) and labelled underneath in a 5x7 pixel font.
"""
import argparse
import numpy as np

FONT = {  # 5x7 glyphs, rows top to bottom, bits left to right
    " ": [0] * 7, "+": [0, 4, 4, 31, 4, 4, 0], ",": [0, 0, 0, 0, 12, 4, 8], "-": [0, 0, 0, 31, 0, 0, 0],
    "(": [2, 4, 8, 8, 8, 4, 2], ")": [8, 4, 2, 2, 2, 4, 8], ".": [0, 0, 0, 0, 0, 12, 12],
    "=": [0, 0, 31, 0, 31, 0, 0], ":": [0, 12, 12, 0, 12, 12, 0],
}
for ch, rows in zip("0123456789", [
        [14, 17, 19, 21, 25, 17, 14], [4, 12, 4, 4, 4, 4, 14], [14, 17, 1, 2, 4, 8, 31], [31, 2, 4, 2, 1, 17, 14],
        [2, 6, 10, 18, 31, 2, 2], [31, 16, 30, 1, 1, 17, 14], [6, 8, 16, 30, 17, 17, 14], [31, 1, 2, 4, 8, 8, 8],
        [14, 17, 17, 14, 17, 17, 14], [14, 17, 17, 15, 1, 2, 12]]):
    FONT[ch] = rows
for ch, rows in zip("ABCDEFGHIJKLMNOPQRSTUVWXYZ", [
        [14, 17, 17, 31, 17, 17, 17], [30, 17, 17, 30, 17, 17, 30], [14, 17, 16, 16, 16, 17, 14], [28, 18, 17, 17, 17, 18, 28],
        [31, 16, 16, 30, 16, 16, 31], [31, 16, 16, 30, 16, 16, 16], [14, 17, 16, 23, 17, 17, 15], [17, 17, 17, 31, 17, 17, 17],
        [14, 4, 4, 4, 4, 4, 14], [7, 2, 2, 2, 2, 18, 12], [17, 18, 20, 24, 20, 18, 17], [16, 16, 16, 16, 16, 16, 31],
        [17, 27, 21, 21, 17, 17, 17], [17, 17, 25, 21, 19, 17, 17], [14, 17, 17, 17, 17, 17, 14], [30, 17, 17, 30, 16, 16, 16],
        [14, 17, 17, 17, 21, 18, 13], [30, 17, 17, 30, 20, 18, 17], [15, 16, 16, 14, 1, 1, 30], [31, 4, 4, 4, 4, 4, 4],
        [17, 17, 17, 17, 17, 17, 14], [17, 17, 17, 17, 17, 10, 4], [17, 17, 17, 21, 21, 21, 10], [17, 17, 10, 4, 10, 17, 17],
        [17, 17, 10, 4, 4, 4, 4], [31, 1, 2, 4, 8, 16, 31]]):
    FONT[ch] = rows


def label_strip(text, width):
    h = 11
    out = np.ones((h, width, 3), np.float32) * 0.95
    x = 2
    for ch in text.upper():
        rows = FONT.get(ch, FONT[" "])
        for r, bits in enumerate(rows):
            for c in range(5):
                if bits >> (4 - c) & 1 and x + c < width:
                    out[2 + r, x + c] = 0.0
        x += 6
    return out


def srgb(x):
    x = np.clip(x, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("images", nargs="+")
    ap.add_argument("--exposure", type=float, default=0.0)
    a = ap.parse_args()
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    panels = []
    for spec in a.images:
        path, _, label = spec.partition(":")
        img = np.array(mi.Bitmap(path), dtype=np.float32)[..., :3] * 2.0 ** a.exposure
        img = srgb(np.nan_to_num(img)).repeat(2, axis=0).repeat(2, axis=1)
        panels.append(np.concatenate([img, label_strip(label or path, img.shape[1])], axis=0))
        panels.append(np.ones((panels[-1].shape[0], 4, 3), np.float32))
    strip = np.concatenate(panels[:-1], axis=1)
    mi.Bitmap((strip * 255 + 0.5).astype(np.uint8), mi.Bitmap.PixelFormat.RGB).write(a.out)


if __name__ == "__main__":
    main()
