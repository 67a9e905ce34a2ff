"""Regenerates the mesh fixtures of this folder and what Mitsuba 3 reads from them.

    python3 make_fixtures.py        (needs the `mitsuba` wheel; 3.9.1 was used)

mitsuba_cube.ply: written by Mitsuba itself (Mesh.write_ply of the built-in cube).
two_meshes_v3.serialized, two_meshes_v4.serialized: written here from the format description
in Mitsuba 3's src/shapes/serialized.cpp (Mitsuba 3 cannot write this format): per mesh an
uncompressed u16 0x041C and u16 version, then a zlib stream with u32 flags, (v4) a NUL-ended
name, u64 vertex and face counts, positions, normals, uvs, u32 indices; at the end of the file
the offsets of the meshes (u32 in v3, u64 in v4) and the u32 mesh count.
Mesh 0: single precision with uvs; mesh 1: double precision with normals and flag 0x0010
(face normals, which Mitsuba 3 ignores). *.expected.txt hold the buffers Mitsuba 3 loads.
"""
import struct
import zlib

import mitsuba as mi

mi.set_variant("scalar_rgb")


def mesh(version, flags, name, pos, nrm, uv, idx, dp=False):
    fmt = "d" if dp else "f"
    body = struct.pack("<I", flags | (0x2000 if dp else 0x1000))
    if version == 4:
        body += name.encode() + b"\0"
    body += struct.pack("<QQ", len(pos) // 3, len(idx) // 3)
    for arr in (pos, nrm, uv):
        if arr:
            body += struct.pack("<%d%s" % (len(arr), fmt), *arr)
    body += struct.pack("<%dI" % len(idx), *idx)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(body)


def dump(f, label, m):
    f.write("%s positions %s\n" % (label, " ".join(repr(float(x)) for x in m.vertex_positions_buffer())))
    f.write("%s normals %s\n" % (label, " ".join(repr(float(x)) for x in m.vertex_normals_buffer())))
    f.write("%s uvs %s\n" % (label, " ".join(repr(float(x)) for x in m.vertex_texcoords_buffer())))
    f.write("%s faces %s\n" % (label, " ".join(str(int(x)) for x in m.faces_buffer())))


cube = mi.load_dict({"type": "cube"})
cube.write_ply("mitsuba_cube.ply")
with open("mitsuba_cube.expected.txt", "w") as f:
    dump(f, "cube", mi.load_dict({"type": "ply", "filename": "mitsuba_cube.ply"}))

pos = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0.5]
idx = [0, 1, 2, 2, 1, 3]
for version in (3, 4):
    a = mesh(version, 0x2, "first", pos, None, [0, 0, 1, 0, 0, 1, 0.25, 0.75], idx)
    b = mesh(version, 0x1 | 0x10, "second", [p * 2 for p in pos[:9]], [0, 0.6, 0.8] * 3, None,
             [0, 1, 2], dp=True)
    table = struct.pack("<2Q" if version == 4 else "<2I", 0, len(a))
    name = "two_meshes_v%d.serialized" % version
    with open(name, "wb") as f:
        f.write(a + b + table + struct.pack("<I", 2))
    with open(name.replace(".serialized", ".expected.txt"), "w") as f:
        for i in (0, 1):
            dump(f, "mesh%d" % i, mi.load_dict({"type": "serialized", "filename": name, "shape_index": i}))
