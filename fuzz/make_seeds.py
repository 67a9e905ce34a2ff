#!/usr/bin/env python3
"""Writes fuzz/fixtures/ (files the xml target's scenes include and read) and the seed inputs of
fuzz/corpus/TARGET/seed-*. Run once from the repository root: python3 fuzz/make_seeds.py.
The fuzzer adds what it finds to the corpus folders; `cargo fuzz cmin` keeps them small."""
import io, os, shutil, struct, zlib
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIX = os.path.join(ROOT, "fuzz", "fixtures")
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
DATA = os.path.join(ROOT, "crates", "scene", "tests", "data")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


OBJ = """# a unit quad with texture coordinates and normals
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 1 0
f 1/1/1 2/2/1 3/3/1 4/4/1
"""
PLY_ASCII = """ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float u
property float v
element face 2
property list uchar int vertex_indices
end_header
-1 0 -1 0 0
1 0 -1 1 0
1 0 1 1 1
-1 0 1 0 1
3 0 1 2
3 0 2 3
"""


def png_bytes():
    img = Image.new("RGB", (4, 4))
    img.putdata([(i * 16, 255 - i * 16, 128) for i in range(16)])
    b = io.BytesIO()
    img.save(b, "PNG")
    return b.getvalue()


def jpeg_bytes():
    img = Image.new("RGB", (8, 8), (200, 100, 50))
    b = io.BytesIO()
    img.save(b, "JPEG", quality=50)
    return b.getvalue()


def hdr_bytes(width, height, scanlines, header=""):
    """A Radiance RGBE file (Ward, Graphics Gems II, "Real pixels"): the "#?RADIANCE" line, header
    lines, a blank line, the "-Y height +X width" line, then each scanline in one of the three
    encodings the image crate reads: "flat" (4 bytes a pixel), "rle" (the 2, 2, width marker
    followed by each of the four components as runs and literal spans) or "old" (flat pixels
    with 1, 1, 1, n markers repeating the previous pixel n times)."""
    out = bytearray(b"#?RADIANCE\n" + header.encode() + b"FORMAT=32-bit_rle_rgbe\n\n")
    out += b"-Y %d +X %d\n" % (height, width)
    for y in range(height):
        row = [((x * 37 + y * 11) % 256, (x * 5) % 256, 128, 128 + (x + y) % 3) for x in range(width)]
        if scanlines == "flat":
            for px in row:
                out += bytes(px)
        elif scanlines == "old":
            out += bytes(row[0])
            out += bytes((1, 1, 1, width - 1))
        else:
            out += bytes((2, 2, width >> 8, width & 255))
            for c in range(4):
                values = [px[c] for px in row]
                half = width // 2
                # a run of the first value over the first half, then literals for the rest
                out += bytes((128 + half, values[0])) + bytes((width - half,)) + bytes(values[half:])
    return bytes(out)


SENSOR = """<sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0 2 5" target="0 0 0" up="0 1 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>"""

SCENES = {
    "include-ref": f"""<scene version="3.0.0">
  {SENSOR}
  <include filename="inc.xml"/>
  <shape type="obj"><string name="filename" value="mesh.obj"/><ref id="inc_white"/>
    <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
</scene>""",
    "include-loop": """<scene version="3.0.0"><include filename="loop.xml"/></scene>""",
    "meshes": f"""<scene version="3.0.0">
  {SENSOR}
  <bsdf type="roughconductor" id="m"><string name="material" value="Au"/>
    <texture type="checkerboard" name="alpha"/></bsdf>
  <shape type="ply"><string name="filename" value="mesh.ply"/><ref id="m"/></shape>
  <shape type="ply"><string name="filename" value="cube.ply"/><ref id="m"/></shape>
  <shape type="serialized"><string name="filename" value="mesh.serialized"/>
    <integer name="shape_index" value="1"/>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="tex.png"/></texture></bsdf></shape>
  <shape type="rectangle"><emitter type="area"><texture type="bitmap" name="radiance">
    <string name="filename" value="tex.exr"/></texture></emitter></shape>
  <emitter type="point"><point name="position" value="0 3 0"/></emitter>
</scene>""",
    "defaults-cycle": """<scene version="3.0.0">
  <default name="a" value="$b"/><default name="b" value="$a"/>
  <bsdf type="diffuse" id="x"><ref id="y"/></bsdf>
  <bsdf type="twosided" id="y"><ref id="x"/></bsdf>
  <shape type="sphere"><float name="radius" value="$a"/><ref id="nowhere"/></shape>
</scene>""",
    "old-version": """<scene version="0.5.0">
  <shape type="sphere"><float name="radius" value="1"/>
    <bsdf type="phong"><float name="exponent" value="30"/></bsdf></shape>
  <emitter type="constant"/>
</scene>""",
}

if __name__ == "__main__":
    for target in ["xml", "obj", "ply", "serialized", "texture"]:
        os.makedirs(os.path.join(CORPUS, target), exist_ok=True)
    write(os.path.join(FIX, "inc.xml"),
          '<scene version="3.0.0"><bsdf type="diffuse" id="inc_white"/></scene>\n')
    write(os.path.join(FIX, "loop.xml"),
          '<scene version="3.0.0"><include filename="loop.xml"/></scene>\n')
    write(os.path.join(FIX, "mesh.obj"), OBJ)
    write(os.path.join(FIX, "mesh.ply"), PLY_ASCII)
    shutil.copy(os.path.join(DATA, "mitsuba_cube.ply"), os.path.join(FIX, "cube.ply"))
    shutil.copy(os.path.join(DATA, "two_meshes_v4.serialized"), os.path.join(FIX, "mesh.serialized"))
    write(os.path.join(FIX, "tex.png"), png_bytes())
    shutil.copy(os.path.join(ROOT, "scenes", "textured-light", "radiance.exr"), os.path.join(FIX, "tex.exr"))

    for name, xml in SCENES.items():
        write(os.path.join(CORPUS, "xml", f"seed-{name}.xml"), xml)
    for scene in ["cornell-box", "veach-mis", "spot-reflector", "brushed-metal", "textured-light"]:
        shutil.copy(os.path.join(ROOT, "scenes", scene, "scene.xml"),
                    os.path.join(CORPUS, "xml", f"seed-{scene}.xml"))
    write(os.path.join(CORPUS, "obj", "seed-quad.obj"), OBJ)
    write(os.path.join(CORPUS, "obj", "seed-negative.obj"),
          "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nf 1 2 3 4\nvt 0.5\n")
    write(os.path.join(CORPUS, "ply", "seed-ascii.ply"), PLY_ASCII)
    shutil.copy(os.path.join(DATA, "mitsuba_cube.ply"), os.path.join(CORPUS, "ply", "seed-binary.ply"))
    for v in ["v3", "v4"]:
        shutil.copy(os.path.join(DATA, f"two_meshes_{v}.serialized"),
                    os.path.join(CORPUS, "serialized", f"seed-{v}.serialized"))
    with open(os.path.join(FIX, "tex.exr"), "rb") as f:
        write(os.path.join(CORPUS, "texture", "seed-exr"), b"\x00" + f.read())
    write(os.path.join(CORPUS, "texture", "seed-png"), b"\x01" + png_bytes())
    write(os.path.join(CORPUS, "texture", "seed-jpeg"), b"\x01" + jpeg_bytes())
    for name, hdr in [("flat", hdr_bytes(3, 2, "flat", "# a comment\nEXPOSURE=1.5\n")),
                      ("rle", hdr_bytes(16, 3, "rle", "PIXASPECT=1.0\nGAMMA=1.0\n")),
                      ("old-rle", hdr_bytes(8, 2, "old", "PRIMARIES=0.64 0.33 0.3 0.6 0.15 0.06 0.3127 0.329\n"))]:
        write(os.path.join(CORPUS, "texture", f"seed-hdr-{name}"), b"\x01" + hdr)
        write(os.path.join(CORPUS, "texture", f"seed-hdr-{name}-bitmap"), b"\x03" + hdr)
