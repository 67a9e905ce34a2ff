#!/usr/bin/env python3
"""Extracts the RGB subset of the Hosek-Wilkie sun and sky datasets that Mitsuba 3 ships (in its
wheel, mitsuba/data/sunsky/) into crates/render/data/sunsky_rgb.bin, which
crates/render/src/emitter/sunsky.rs embeds.

    python3 scripts/sunsky_data.py \
        "$(python3 -c 'import mitsuba, os; print(os.path.dirname(mitsuba.__file__))')/data/sunsky" \
        crates/render/data/sunsky_rgb.bin

The inputs are Mitsuba's "tensor_file" containers (magic "tensor_file\\0", u16 version, u32 field
count, then per field: u16 name length, name, u16 ndim, u8 dtype, u64 byte offset, ndim × u64
shape; little-endian), read here without Mitsuba. The datasets are Hosek and Wilkie's (BSD
3-clause, see crates/render/data/SUNSKY_LICENSE); only their values are carried over.

The output is little-endian: the 8-byte magic b"MLSUNSKY", u32 version 1, u32 block count, then
per block a u32 element count followed by that many f32 values, in this order:

  1. sky_params_rgb  [turbidity 10, albedo 2, control point 6, channel 3, parameter 9]
  2. sky_rad_rgb     [turbidity 10, albedo 2, control point 6, channel 3]
  3. sun_rad_rgb     [turbidity 10, segment 45, channel 3, polynomial 4, limb darkening 6]
  4. sun_irradiance  [turbidity 10, elevation 30 (2°, 5°, …, 89°), wavelength 11 (320…720 nm)]
  5. srgb_response   [wavelength 11, channel 3]: the CIE 1931 → linear sRGB response at those
     wavelengths as Mitsuba 3 tabulates it (mitsuba.linear_rgb_rec, which is zero below 360 nm),
     queried from the wheel when the mitsuba module imports, used to turn the spectral sun
     irradiance into RGB the way Mitsuba's RGB variants do.
"""
import struct
import sys

import numpy as np

DTYPES = {1: "<u1", 2: "<i1", 3: "<u2", 4: "<i2", 5: "<u4", 6: "<i4", 7: "<u8", 8: "<i8",
          9: "<f2", 10: "<f4", 11: "<f8"}


def read_tensor_file(path):
    data = open(path, "rb").read()
    magic = b"tensor_file\0"
    if not data.startswith(magic):
        raise SystemExit(f"{path}: not a tensor_file")
    pos = len(magic)
    _version, count = struct.unpack_from("<HI", data, pos)
    pos += 6
    fields = {}
    for _ in range(count):
        (name_len,) = struct.unpack_from("<H", data, pos)
        pos += 2
        name = data[pos:pos + name_len].decode()
        pos += name_len
        ndim, dtype, offset = struct.unpack_from("<HBQ", data, pos)
        pos += 11
        shape = struct.unpack_from(f"<{ndim}Q", data, pos)
        pos += 8 * ndim
        dt = np.dtype(DTYPES[dtype])
        n = int(np.prod(shape))
        fields[name] = np.frombuffer(data, dt, n, offset).reshape(shape)
    return fields


def srgb_response():
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    return np.array([list(mi.linear_rgb_rec(float(l))) for l in range(320, 721, 40)])


def main():
    src, out = sys.argv[1], sys.argv[2]
    sets = read_tensor_file(f"{src}/sunsky_datasets.bin")
    samp = read_tensor_file(f"{src}/sampling_data.bin")
    blocks = [
        (sets["sky_params_rgb"], (10, 2, 6, 3, 9)),
        (sets["sky_rad_rgb"], (10, 2, 6, 3)),
        (sets["sun_rad_rgb"], (10, 45, 3, 4, 6)),
        (samp["sun_irradiance"], (10, 30, 11)),
        (srgb_response(), (11, 3)),
    ]
    with open(out, "wb") as f:
        f.write(b"MLSUNSKY")
        f.write(struct.pack("<II", 1, len(blocks)))
        for a, shape in blocks:
            if a.shape != shape:
                raise SystemExit(f"unexpected shape {a.shape}, wanted {shape}")
            flat = np.ascontiguousarray(a, dtype="<f4").ravel()
            f.write(struct.pack("<I", flat.size))
            f.write(flat.tobytes())
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
