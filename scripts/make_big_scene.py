#!/usr/bin/env python3
"""Writes a ≥ 1.05 M-triangle Mitsuba 3 scene of ~300 OBJ files: the loading benchmark of issue 30
(a stand-in for the 293-mesh, 1.05 M-triangle kitchen of that issue).

    python3 scripts/make_big_scene.py --out target/bench-scenes/kitchen-1m

What it builds, deterministically (same bytes on every run; no randomness, no timestamps):

- The 65 OBJ meshes of ../shared/scenes/living-room ("The Grey & White Room" by Wig42, Mitsuba
  version by Benedikt Bitterli, CC BY 3.0), each refined by midpoint subdivision (every triangle
  split into four at its edge midpoints, which are shared between neighbours, so the surface is
  unchanged and stays watertight; positions, texture coordinates and normals interpolated
  linearly, normals renormalised). Every mesh is subdivided once; then, in file-name order,
  meshes are subdivided once more until the scene holds at least TARGET_TRIANGLES triangles.
- Each refined mesh is cut, in face order (the four children of a face stay together, and the
  source meshes are stored in spatially coherent order), into pieces of at most CHUNK triangles,
  each written as its own OBJ file `meshes/NNN.obj` with only the vertices it uses. The piece
  size is chosen so that there are about TARGET_FILES files.
- `scene.xml` (version 3.0.0): the living room's camera (fov 90), a `path` integrator with
  Mitsuba's default max_depth, materials in the spirit of the original ones but without
  textures or masks (diffuse, plastic, roughplastic, conductor, roughconductor), the original
  `face_normals` flags, a constant environment (daylight through the windows) and two small
  rectangular area lights under the ceiling.
- `ATTRIBUTION.md` and `LICENSE.txt`: the source scene's licence and credit, with the changes
  made here, as CC BY 3.0 requires.

The generated files are not committed (about 90 MB); the script prints the triangle and file
counts. Only the standard library is used.
"""
import argparse
import os
import re
import sys
import xml.etree.ElementTree as ET

TARGET_TRIANGLES = 1_050_000
TARGET_FILES = 300

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SOURCE = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "scenes", "living-room"))

# The living room's materials (its scene-mitsuba3.xml ids), re-expressed without textures, masks
# or glass: (plugin, properties). Colours of textured originals are the textures' rough means.
MATERIALS = {
    "Dirt": ("diffuse", {"reflectance": "0.098504, 0.045968, 0.035887"}),
    "Floor": ("roughplastic", {"alpha": 0.15, "diffuse_reflectance": "0.35, 0.22, 0.12"}),
    "TableWood": ("roughplastic", {"alpha": 0.05, "diffuse_reflectance": "0.30, 0.17, 0.08"}),
    "Sofa": ("diffuse", {"reflectance": "0.8, 0.8, 0.8"}),
    "SofaLegs": ("diffuse", {"reflectance": "0.1, 0.1, 0.1"}),
    "Walls": ("diffuse", {"reflectance": "0.1, 0.1, 0.1"}),
    "Paneling": ("plastic", {"diffuse_reflectance": "0.8, 0.8, 0.8"}),
    "Mirror": ("conductor", {}),
    "BrushedStainlessSteel": ("roughconductor", {"alpha": 0.05, "material": "Cr"}),
    "MattePaint": ("diffuse", {"reflectance": "0.578596, 0.578596, 0.578596"}),
    "Painting": ("diffuse", {"reflectance": "0.45, 0.35, 0.25"}),
    "PaintingBack": ("diffuse", {"reflectance": "0.26, 0.25, 0.14"}),
    "Glass": ("plastic", {"diffuse_reflectance": "0.02, 0.02, 0.02"}),
    "PlantPot": ("diffuse", {"reflectance": "0.1, 0.1, 0.1"}),
    "FireplaceGlass": ("conductor", {"material": "Al"}),
    "Transluscent": ("diffuse", {"reflectance": "0.9, 0.9, 0.9"}),
    "Leaves": ("diffuse", {"reflectance": "0.12, 0.30, 0.06"}),
    "Branches": ("diffuse", {"reflectance": "0.160444, 0.0824142, 0.0199178"}),
}
FALLBACK_MATERIAL = ("diffuse", {"reflectance": "0.5, 0.5, 0.5"})

CAMERA = (
    "0.264209 0.071763 -0.961792 5.10518 -2.81996e-008 0.997228 0.074407 0.731065 "
    "0.964465 -0.019659 0.263476 -2.31789 0 0 0 1"
)


def read_obj(path):
    """(v, vt, vn, faces) with faces as lists of (vi, ti, ni) 0-based triples (−1: absent),
    fan-triangulated."""
    v, vt, vn, faces = [], [], [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            k = t[0]
            if k == "v":
                v.append(tuple(float(x) for x in t[1:4]))
            elif k == "vt":
                vt.append(tuple(float(x) for x in t[1:3]))
            elif k == "vn":
                vn.append(tuple(float(x) for x in t[1:4]))
            elif k == "f":
                corners = []
                for c in t[1:]:
                    parts = c.split("/")
                    idx = []
                    for j, n in enumerate((len(v), len(vt), len(vn))):
                        s = parts[j] if j < len(parts) else ""
                        if s == "":
                            idx.append(-1)
                        else:
                            i = int(s)
                            idx.append(i - 1 if i > 0 else n + i)
                    corners.append(tuple(idx))
                for j in range(1, len(corners) - 1):
                    faces.append((corners[0], corners[j], corners[j + 1]))
    return v, vt, vn, faces


def mid(a, b):
    return tuple((x + y) * 0.5 for x, y in zip(a, b))


def mid_normal(a, b):
    m = mid(a, b)
    n = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) ** 0.5
    return tuple(x / n for x in m) if n > 1e-12 else a


def subdivide(v, vt, vn, faces):
    """One 1-to-4 midpoint subdivision; edge midpoints are shared per attribute array."""
    v, vt, vn = list(v), list(vt), list(vn)
    caches = ({}, {}, {})
    arrays = (v, vt, vn)
    mids = (mid, mid, mid_normal)

    def midpoint(a, b):
        out = []
        for k in range(3):
            i, j = a[k], b[k]
            if i < 0 or j < 0:
                out.append(-1)
                continue
            key = (i, j) if i < j else (j, i)
            m = caches[k].get(key)
            if m is None:
                m = len(arrays[k])
                arrays[k].append(mids[k](arrays[k][key[0]], arrays[k][key[1]]))
                caches[k][key] = m
            out.append(m)
        return tuple(out)

    out = []
    for a, b, c in faces:
        ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return v, vt, vn, out


def fmt(x):
    s = f"{x:.7g}"
    return "0" if s == "-0" else s


def write_chunk(path, v, vt, vn, faces):
    remap = ({}, {}, {})
    lines_v, lines_vt, lines_vn, lines_f = [], [], [], []
    arrays = (v, vt, vn)
    outs = (lines_v, lines_vt, lines_vn)
    keys = ("v", "vt", "vn")
    for face in faces:
        corner_txt = []
        for corner in face:
            ids = []
            for k in range(3):
                i = corner[k]
                if i < 0:
                    ids.append("")
                    continue
                r = remap[k].get(i)
                if r is None:
                    r = len(remap[k]) + 1
                    remap[k][i] = r
                    outs[k].append(keys[k] + " " + " ".join(fmt(x) for x in arrays[k][i]))
                ids.append(str(r))
            if ids[2]:
                corner_txt.append(f"{ids[0]}/{ids[1]}/{ids[2]}")
            elif ids[1]:
                corner_txt.append(f"{ids[0]}/{ids[1]}")
            else:
                corner_txt.append(ids[0])
        lines_f.append("f " + " ".join(corner_txt))
    with open(path, "w", newline="\n") as f:
        for block in (lines_v, lines_vt, lines_vn, lines_f):
            if block:
                f.write("\n".join(block))
                f.write("\n")


def source_shapes(source):
    """(mesh file, material id, face_normals) of the living room, in its file order."""
    tree = ET.parse(os.path.join(source, "scene-mitsuba3.xml"))
    out = []
    for shape in tree.getroot().iter("shape"):
        if shape.get("type") != "obj":
            continue
        filename = ref = None
        face_normals = False
        for c in shape:
            if c.tag == "string" and c.get("name") == "filename":
                filename = c.get("value")
            elif c.tag == "ref":
                ref = c.get("id")
            elif c.tag == "boolean" and c.get("name") == "faceNormals":
                face_normals = c.get("value") == "true"
        out.append((filename, ref, face_normals))
    return out


def bsdf_xml(mid_, plugin, props):
    lines = [f'    <bsdf type="twosided" id="{mid_}">', f'        <bsdf type="{plugin}">']
    for name, value in props.items():
        if isinstance(value, float):
            lines.append(f'            <float name="{name}" value="{value}"/>')
        elif name == "material":
            lines.append(f'            <string name="{name}" value="{value}"/>')
        else:
            lines.append(f'            <rgb name="{name}" value="{value}"/>')
    lines += ["        </bsdf>", "    </bsdf>"]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="output folder (created)")
    ap.add_argument("--source", default=DEFAULT_SOURCE, help="the living-room scene folder")
    a = ap.parse_args()

    shapes = source_shapes(a.source)
    meshes = []
    for filename, ref, face_normals in shapes:
        v, vt, vn, faces = read_obj(os.path.join(a.source, filename))
        meshes.append([filename, ref, face_normals, (v, vt, vn, faces), 0])
    # Subdivision levels: one everywhere, then a second in file-name order up to the target.
    total = sum(4 * len(m[3][3]) for m in meshes)
    for m in sorted(meshes, key=lambda m: m[0]):
        m[4] = 1
    for m in sorted(meshes, key=lambda m: m[0]):
        if total >= TARGET_TRIANGLES:
            break
        m[4] = 2
        total += 12 * len(m[3][3])
    counts = [len(m[3][3]) * 4 ** m[4] for m in meshes]
    # The largest piece size that gives at least TARGET_FILES files.
    lo, hi = 1, max(counts)
    while lo < hi:
        c = (lo + hi + 1) // 2
        if sum(-(-n // c) for n in counts) >= TARGET_FILES:
            lo = c
        else:
            hi = c - 1
    chunk = lo

    out_meshes = os.path.join(a.out, "meshes")
    os.makedirs(out_meshes, exist_ok=True)
    for old in os.listdir(out_meshes):
        if re.fullmatch(r"\d+\.obj", old):
            os.remove(os.path.join(out_meshes, old))
    shape_xml = []
    n_files = 0
    n_tris = 0
    for filename, ref, face_normals, data, level in meshes:
        v, vt, vn, faces = data
        for _ in range(level):
            v, vt, vn, faces = subdivide(v, vt, vn, faces)
        for start in range(0, len(faces), chunk):
            piece = faces[start : start + chunk]
            name = f"meshes/{n_files:03d}.obj"
            write_chunk(os.path.join(a.out, name), v, vt, vn, piece)
            n_files += 1
            n_tris += len(piece)
            lines = [f'    <shape type="obj">', f'        <string name="filename" value="{name}"/>']
            if face_normals:
                lines.append('        <boolean name="face_normals" value="true"/>')
            mat = ref if ref in MATERIALS else "Fallback"
            lines += [f'        <ref id="{mat}"/>', "    </shape>"]
            shape_xml.append("\n".join(lines))
        print(f"{filename}: {len(data[3])} -> {len(faces)} triangles (level {level})", file=sys.stderr)

    used = {m[1] if m[1] in MATERIALS else "Fallback" for m in meshes}
    bsdfs = []
    for mid_ in sorted(used):
        plugin, props = MATERIALS.get(mid_, FALLBACK_MATERIAL)
        bsdfs.append(bsdf_xml(mid_, plugin, props))

    lights = []
    for x, z in ((1.6, -1.6), (3.4, -2.6)):
        lights.append(
            "\n".join(
                [
                    '    <shape type="rectangle">',
                    '        <transform name="to_world">',
                    '            <scale value="0.25"/>',
                    '            <rotate x="1" angle="90"/>',
                    f'            <translate x="{x}" y="2.75" z="{z}"/>',
                    "        </transform>",
                    '        <emitter type="area">',
                    '            <rgb name="radiance" value="12, 11, 9.5"/>',
                    "        </emitter>",
                    "    </shape>",
                ]
            )
        )

    scene = "\n".join(
        [
            '<scene version="3.0.0">',
            "    <!-- Generated by scripts/make_big_scene.py: "
            f"{n_tris} triangles in {n_files} OBJ files (see ATTRIBUTION.md). -->",
            '    <default name="spp" value="16"/>',
            '    <default name="resx" value="320"/>',
            '    <default name="resy" value="180"/>',
            '    <integrator type="path"/>',
            '    <sensor type="perspective">',
            '        <float name="fov" value="90"/>',
            '        <transform name="to_world">',
            f'            <matrix value="{CAMERA}"/>',
            "        </transform>",
            '        <sampler type="independent">',
            '            <integer name="sample_count" value="$spp"/>',
            "        </sampler>",
            '        <film type="hdrfilm">',
            '            <integer name="width" value="$resx"/>',
            '            <integer name="height" value="$resy"/>',
            '            <rfilter type="tent"/>',
            "        </film>",
            "    </sensor>",
            *bsdfs,
            *shape_xml,
            *lights,
            '    <emitter type="constant">',
            '        <rgb name="radiance" value="1.2, 1.25, 1.4"/>',
            "    </emitter>",
            "</scene>",
            "",
        ]
    )
    with open(os.path.join(a.out, "scene.xml"), "w", newline="\n") as f:
        f.write(scene)

    with open(os.path.join(a.source, "LICENSE.txt"), "rb") as f:
        licence = f.read()
    with open(os.path.join(a.out, "LICENSE.txt"), "wb") as f:
        f.write(licence)
    with open(os.path.join(a.source, "ATTRIBUTION.md")) as f:
        source_attribution = f.read()
    with open(os.path.join(a.out, "ATTRIBUTION.md"), "w", newline="\n") as f:
        f.write(
            "# Loading benchmark scene (generated; not the original)\n\n"
            "Generated by `scripts/make_big_scene.py` from the meshes of \"The Grey & White Room\" "
            "by Wig42 (Blend Swap), Mitsuba version by Benedikt Bitterli "
            "(https://benedikt-bitterli.me/resources/), licensed under CC BY 3.0 "
            "(https://creativecommons.org/licenses/by/3.0/); the licence notice is in LICENSE.txt.\n\n"
            "**Changes made:** every mesh refined by 1-to-4 midpoint subdivision (once, or twice "
            "for some), the meshes cut into pieces and written as separate OBJ files, the "
            "materials replaced by untextured diffuse, plastic and metal ones, the environment "
            "map replaced by a constant environment and two area lights added, the scene "
            f"rewritten as Mitsuba 3.0.0 XML. Result: {n_tris} triangles in {n_files} OBJ files.\n\n"
            "The attribution of the source copy follows.\n\n---\n\n" + source_attribution
        )
    print(f"{n_tris} triangles in {n_files} OBJ files (pieces of at most {chunk}) -> "
          f"{os.path.join(a.out, 'scene.xml')}")


if __name__ == "__main__":
    main()
