#!/usr/bin/env python3
"""Writes the OpenEXR seeds of the texture targets, fuzz/corpus/texture/seed-exr-*, with the
reference implementation's Python bindings (not with the `exr` crate the renderer reads with):

    python3 -m venv /tmp/exrenv && /tmp/exrenv/bin/pip install OpenEXR==3.5.3 numpy
    /tmp/exrenv/bin/python fuzz/make_exr_seeds.py

Until round 11 the EXR half of the campaign had one seed (a small ZIP scanline file), and every
other compression, pixel type and layout had to be reached by mutation; valid compressed data
for each of them is what mutation finds slowest. These files give every compression OpenEXR
writes a valid instance of each layout the reader meets.

Each file is `PICK + exr bytes`; PICK is the texture targets' first byte (even: EXR), cycled
through 0, 2, 4, 6 so that both readers (`decode_exr`, and `BitmapImage::decode` raw or not)
get every kind. `crates/fuzzing/tests/openexr_seeds.rs` checks that the reader decodes them to
the values written, so the names below are also a contract with that test:

    seed-exr-COMPRESSION-VARIANT

VARIANT (all pixel values follow `pattern` or `noise`, which the test recomputes):
    half-rgb, float-rgb, uint-rgb   scanline 13 x 7, one pixel type for R, G, B
    mixed-rgba                      R half, G float, B uint, A half
    tall-decreasing                 9 x 37 half RGB, several chunks, lines stored bottom-up
    window                          half RGB whose data window starts at (-3, 2)
    tiled                           half RGBA, 8 x 4 tiles, one level
    noise                           half RGB 13 x 7 whose values vary within every 4 x 4 block
    mipmap-down, mipmap-up, ripmap  float / half RGB, mipmaps rounded down / up, ripmaps; the
                                    bindings write level 0 alone and leave the smaller levels'
                                    offset-table entries 0, as OpenEXR does for unwritten levels
    luminance                       half Y alone, which the reader takes as grey
    layer                           "diffuse.R"-style names and Z, which it refuses
    special                         NaN and infinities (seed only)
and two multi-part files, seed-exr-multipart-*, and two ZIP half RGB 13 x 7 `pattern` files
whose headers hold every standard attribute exr gives a field of its own and custom attributes
of the other types OpenEXR writes, seed-exr-zip-attributes-{latlong,cube}. Those were added in
round 16, when 49 of the 64 PCs the EXR half had gained in 40 minutes were in exr's
`Header::read`, on inputs with a few standard attributes beside a damaged one: a header with
all of them lets one mutation reach each field. For the lossy seeds (see `lossy`) the script
also writes OpenEXR's own decoding to crates/fuzzing/tests/data/openexr_lossy_decoded.txt.
"""
import fractions
import os
import sys

import numpy as np
import OpenEXR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "fuzz", "corpus", "texture")

LOSSY_DECODED = os.path.join(ROOT, "crates", "fuzzing", "tests", "data", "openexr_lossy_decoded.txt")

# The variants crates/fuzzing/tests/openexr_seeds.rs decodes and compares.
CHECKED = ("half-rgb", "float-rgb", "uint-rgb", "mixed-rgba", "tall-decreasing", "window",
           "tiled", "mipmap-down", "mipmap-up", "ripmap", "noise", "luminance")
LEVELS = ("mipmap-down", "mipmap-up", "ripmap")

COMPRESSIONS = {
    "none": OpenEXR.NO_COMPRESSION,
    "rle": OpenEXR.RLE_COMPRESSION,
    "zips": OpenEXR.ZIPS_COMPRESSION,
    "zip": OpenEXR.ZIP_COMPRESSION,
    "piz": OpenEXR.PIZ_COMPRESSION,
    "pxr24": OpenEXR.PXR24_COMPRESSION,
    "b44": OpenEXR.B44_COMPRESSION,
    "b44a": OpenEXR.B44A_COMPRESSION,
    "dwaa": OpenEXR.DWAA_COMPRESSION,
    "dwab": OpenEXR.DWAB_COMPRESSION,
    "zstd": OpenEXR.ZSTD_COMPRESSION,
    "htj2k32": OpenEXR.HTJ2K32_COMPRESSION,
}


def pattern(h, w, c):
    """Values in {-0.75, -0.5, ..., 1.75}, constant on 4 x 4 blocks of the data window (so that
    B44 stores them exactly) and exact in half, float and (times 4, plus 3) uint."""
    j, i = np.mgrid[0:h, 0:w]
    return (((3 * (i // 4) + 5 * (j // 4) + 7 * c) % 11) - 3) / 4.0


def noise(h, w, c):
    """Multiples of 1/64 in [-4, 12), a multiplicative hash of (column, row, channel): exact in
    half, different within every block."""
    j, i = np.mgrid[0:h, 0:w]
    key = (i * 73 + j * 151 + c * 37) * 2654435761 % (1 << 32)
    return (key >> 22) / 64.0 - 4.0


def planes(h, w, channels, kinds, values=pattern):
    """{name: array} with `kinds` naming each channel's numpy type."""
    out = {}
    for c, (name, kind) in enumerate(zip(channels, kinds)):
        v = values(h, w, c)
        out[name] = (v * 4 + 3).astype("uint32") if kind == "uint32" else v.astype(kind)
    return out


def tiles(size_x, size_y, mode, rounding=OpenEXR.ROUND_DOWN):
    t = OpenEXR.TileDescription()
    t.xSize, t.ySize, t.mode, t.roundingMode = size_x, size_y, mode, rounding
    return t


def variants(compression):
    """(variant, header, channels) for one compression."""
    rgb = ("R", "G", "B")
    base = {"compression": compression, "type": OpenEXR.scanlineimage}
    tiled = {"compression": compression, "type": OpenEXR.tiledimage}
    yield "half-rgb", base, planes(7, 13, rgb, ["float16"] * 3)
    yield "float-rgb", base, planes(7, 13, rgb, ["float32"] * 3)
    yield "uint-rgb", base, planes(7, 13, rgb, ["uint32"] * 3)
    yield "mixed-rgba", base, planes(
        7, 13, rgb + ("A",), ["float16", "float32", "uint32", "float16"])
    yield "tall-decreasing", dict(base, lineOrder=OpenEXR.DECREASING_Y), planes(
        37, 9, rgb, ["float16"] * 3)
    yield "window", dict(base, dataWindow=((-3, 2), (9, 8)), displayWindow=((0, 0), (15, 15))), \
        planes(7, 13, rgb, ["float16"] * 3)
    yield "tiled", dict(tiled, tiles=tiles(8, 4, OpenEXR.ONE_LEVEL)), planes(
        7, 13, rgb + ("A",), ["float16"] * 4)
    yield "mipmap-down", dict(tiled, tiles=tiles(4, 4, OpenEXR.MIPMAP_LEVELS)), planes(
        7, 13, rgb, ["float32"] * 3)
    yield "mipmap-up", dict(tiled, tiles=tiles(8, 8, OpenEXR.MIPMAP_LEVELS, OpenEXR.ROUND_UP)), \
        planes(7, 13, rgb, ["float16"] * 3)
    yield "ripmap", dict(tiled, tiles=tiles(4, 4, OpenEXR.RIPMAP_LEVELS)), planes(
        7, 13, rgb, ["float16"] * 3)
    yield "noise", base, planes(7, 13, rgb, ["float16"] * 3, noise)
    yield "luminance", base, planes(7, 13, ("Y",), ["float16"])
    yield "layer", base, planes(7, 13, ("diffuse.R", "diffuse.G", "diffuse.B", "Z"),
                                ["float16", "float16", "float16", "float32"])
    special = np.array([np.nan, np.inf, -np.inf, 65504, 6e-8, -0.0, 1, 0], "float16")
    yield "special", base, {n: np.resize(np.roll(special, k), (7, 13))
                            for k, n in enumerate(rgb)}


def every_attribute(envmap, line_order):
    """The header of the attribute seeds: each standard attribute that exr 1.74's
    `Header::read` stores in a field of its own, with a valid value of the type it expects, and
    custom attributes of every other type the bindings write (exr keeps those by name)."""
    chromaticities = (0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329)
    return {
        "compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
        "name": "beauty", "view": "left", "multiView": ["left", "right"],
        "owner": "manylight", "comments": "fuzz seed", "capDate": "2026:12:18 06:00:00",
        "software": "make_exr_seeds.py", "wrapmodes": "clamp,periodic",
        "renderingTransform": "rt", "lookModTransform": "lmt",
        "utcOffset": 3600.0, "longitude": 8.5, "latitude": 47.4, "altitude": 400.0,
        "focus": 2.5, "expTime": 0.01, "aperture": 2.8, "isoSpeed": 100.0,
        "near": 0.1, "far": 1000.0, "fieldOfViewHorizontal": 1.0, "fieldOfViewVertical": 0.6,
        "whiteLuminance": 100.0, "adoptedNeutral": (0.3127, 0.329), "xDensity": 72.0,
        "dwaCompressionLevel": 45.0, "chromaticities": chromaticities, "envmap": envmap,
        # film manufacturer, type, prefix, count, perforation offset, per frame, per count
        "keyCode": OpenEXR.KeyCode(1, 2, 3, 4, 5, 4, 64),
        # hours, minutes, seconds, frame, 6 flags, 8 binary groups
        "timeCode": OpenEXR.TimeCode(1, 2, 3, 4, 0, 1, 0, 1, 0, 1, 1, 2, 3, 4, 5, 6, 7, 8),
        "framesPerSecond": fractions.Fraction(24000, 1001),
        "deepImageState": fractions.Fraction(1, 1),
        "worldToCamera": np.eye(4, dtype="float32"), "worldToNDC": np.eye(4, dtype="float32"),
        "originalDataWindow": ((0, 0), (12, 6)),
        "preview": OpenEXR.PreviewImage(np.arange(24, dtype="uint8").reshape(2, 3, 4)),
        "customInt": 7, "customFloat": 0.5, "customString": "s", "customLineOrder": line_order,
        "customV2i": (1, 2), "customV3i": (1, 2, 3), "customV3f": (1.0, 2.0, 3.0),
        "customBox2f": ((0.0, 0.0), (1.0, 1.0)), "customM33f": np.eye(3, dtype="float32"),
        "customRational": fractions.Fraction(1, 3), "customChromaticities": chromaticities,
        "customTimeCode": OpenEXR.TimeCode(5, 6, 7, 8, 1, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0),
        "customBytes": OpenEXR.Bytes(b"\x00\x01\x02", "blob"),
        # Types exr does not know, which it keeps as opaque bytes.
        "customM33d": np.eye(3), "customM44d": np.eye(4), "customV2d": np.array([1.0, 2.0]),
    }


def main():
    if not os.path.isdir(OUT):
        sys.exit(f"{OUT}: no such folder (run from the repository checkout)")
    written = []
    for cname, compression in COMPRESSIONS.items():
        for variant, header, channels in variants(compression):
            # File() adds the windows it infers to the dict it is given: give it a copy.
            written.append((f"seed-exr-{cname}-{variant}", OpenEXR.File(dict(header), channels)))
    rgb = ("R", "G", "B")
    z_then_rgb = [
        OpenEXR.Part({"compression": OpenEXR.ZIP_COMPRESSION},
                     planes(7, 13, ("Z",), ["float32"]), "depth"),
        OpenEXR.Part({"compression": OpenEXR.PIZ_COMPRESSION},
                     planes(7, 13, rgb, ["float16"] * 3), "beauty"),
    ]
    two_rgb = [
        OpenEXR.Part({"compression": OpenEXR.PXR24_COMPRESSION},
                     planes(7, 13, rgb, ["float32"] * 3), "first"),
        # The parts of a file share their display window.
        OpenEXR.Part({"compression": OpenEXR.B44A_COMPRESSION, "type": OpenEXR.tiledimage,
                      "tiles": tiles(4, 4, OpenEXR.ONE_LEVEL), "dataWindow": ((0, 0), (5, 4)),
                      "displayWindow": ((0, 0), (12, 6))},
                     planes(5, 6, rgb, ["float16"] * 3), "second"),
    ]
    written.append(("seed-exr-multipart-z-then-rgb", OpenEXR.File(z_then_rgb)))
    written.append(("seed-exr-multipart-two-rgb", OpenEXR.File(two_rgb)))
    for name, envmap, line_order in (("latlong", OpenEXR.ENVMAP_LATLONG, OpenEXR.INCREASING_Y),
                                     ("cube", OpenEXR.ENVMAP_CUBE, OpenEXR.RANDOM_Y)):
        written.append((f"seed-exr-zip-attributes-{name}",
                        OpenEXR.File(every_attribute(envmap, line_order),
                                     planes(7, 13, rgb, ["float16"] * 3))))
    scratch = os.path.join(OUT, ".seed.exr")
    decoded = ["# R, G, B of every pixel (rows from the top) of the lossy seeds, as OpenEXR "
               "3.5.3 decodes them: NAME WIDTH HEIGHT VALUES (written by fuzz/make_exr_seeds.py)"]
    for k, (name, exr) in enumerate(written):
        exr.write(scratch)
        with open(scratch, "rb") as f:
            data = bytes([2 * (k % 4)]) + f.read()
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)
        if lossy(name):
            channels = OpenEXR.File(scratch, separate_channels=True).channels()
            grey = "R" not in channels  # Y alone, which the reader replicates to R, G, B
            rgb = np.stack([channels["Y" if grey else c].pixels.astype("float32")
                            for c in "RGB"], axis=-1)
            values = " ".join(str(v) for v in rgb.reshape(-1))
            decoded.append(f"{name} {rgb.shape[1]} {rgb.shape[0]} {values}")
    os.remove(scratch)
    with open(LOSSY_DECODED, "w") as f:
        f.write("\n".join(decoded) + "\n")
    print(f"{len(written)} seeds in {OUT}; {len(decoded) - 1} decoded into {LOSSY_DECODED}")


def lossy(name):
    """The seeds the test compares with OpenEXR's decoding rather than with the values written:
    DWAA and DWAB (lossy for R, G, B) and B44 on half data that varies within its blocks."""
    cname, variant = name[len("seed-exr-"):].split("-", 1)
    if cname in ("dwaa", "dwab"):
        # The bindings refuse to read back the mipmaps they wrote (the zero table entries);
        # Mitsuba 3 reads them, but the test has no reference decoding of the DWA ones.
        return variant in CHECKED and variant not in LEVELS
    return cname in ("b44", "b44a") and variant == "noise"


if __name__ == "__main__":
    main()
