#!/usr/bin/env python3
"""Which property names Mitsuba 3 references, per plugin that manylight also reads, found by
asking the `mitsuba` wheel (scalar_rgb): each candidate name is loaded alone into the plugin,
and a name is *referenced* unless Mitsuba answers "unreferenced property". Candidates are the
identifiers in the plugin's shared library and in libmitsuba (base classes), the names in
manylight's loader and in every scene here and in ../shared, and Mitsuba's documented names;
names read only beside another (fov_axis with fov) are tried in those contexts too. Writes the Rust table crates/scene/src/plugins/mitsuba_names.rs.

    python3 scripts/mitsuba_property_names.py [--out crates/scene/src/plugins/mitsuba_names.rs]
"""
import argparse, os, re, subprocess, sys
import mitsuba as mi

mi.set_variant("scalar_rgb")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIX = os.path.join(ROOT, "fuzz", "fixtures")
MI = os.path.dirname(mi.__file__)

# (kind, plugin, minimal valid dict, where the candidate goes: a path of keys into the dict)
def plugins():
    diffuse = {"type": "diffuse"}
    out = []
    for p, base in [("sphere", {}), ("rectangle", {}), ("cube", {}), ("disk", {}),
                    ("obj", {"filename": f"{FIX}/mesh.obj"}), ("ply", {"filename": f"{FIX}/mesh.ply"}),
                    ("serialized", {"filename": f"{FIX}/mesh.serialized"}), ("cylinder", {})]:
        out.append(("shape", p, dict(type=p, **base), []))
    for p, base in [("diffuse", {}), ("roughdiffuse", {}), ("conductor", {}), ("roughconductor", {}),
                    ("dielectric", {}), ("thindielectric", {}), ("roughdielectric", {}),
                    ("plastic", {}), ("roughplastic", {}), ("principled", {}), ("principledthin", {}),
                    ("null", {}),
                    ("twosided", {"a": diffuse}), ("mask", {"a": diffuse}),
                    ("blendbsdf", {"weight": 0.5, "a": diffuse, "b": dict(diffuse)}),
                    ("bumpmap", {"a": diffuse, "t": {"type": "bitmap", "filename": f"{FIX}/tex.png"}}),
                    ("normalmap", {"a": diffuse, "normalmap": {"type": "bitmap", "raw": True,
                                                               "filename": f"{FIX}/tex.png"}})]:
        out.append(("bsdf", p, dict(type=p, **base), []))
    out.append(("emitter", "area", {"type": "rectangle", "e": {"type": "area"}}, ["e"]))
    for p, base in [("point", {}), ("spot", {}), ("directional", {}), ("constant", {}),
                    ("envmap", {"filename": f"{FIX}/tex.exr"}), ("sunsky", {})]:
        out.append(("emitter", p, dict(type=p, **base), []))
    for p, base in [("bitmap", {"filename": f"{FIX}/tex.png"}), ("checkerboard", {})]:
        out.append(("texture", p, dict(type=p, **base), []))
    out.append(("sensor", "perspective", {"type": "perspective"}, []))
    out.append(("sensor", "thinlens", {"type": "thinlens", "aperture_radius": 0.1}, []))
    out.append(("sensor", "orthographic", {"type": "orthographic"}, []))
    for p in ["hdrfilm", "ldrfilm"]:
        out.append(("film", p, {"type": p}, []))
    for p in ["box", "tent", "gaussian", "mitchell", "lanczos"]:
        out.append(("rfilter", p, {"type": p}, []))
    return out


# Names too short for `strings` to find reliably (compilers build short literals in code), and
# the parameters Mitsuba 3's plugin documentation lists.
KNOWN = """fov fov_axis near_clip far_clip focus_distance aperture_radius focal_length width height
crop_offset_x crop_offset_y crop_width crop_height sample_border pixel_format component_format
file_format rfilter int_ior ext_ior eta k alpha alpha_u alpha_v distribution sample_visible
reflectance diffuse_reflectance specular_reflectance specular_transmittance nonlinear weight
opacity scale radiance intensity irradiance direction position cutoff_angle beam_width filename
to_world to_uv filter_type wrap_mode raw color0 color1 center radius flip_normals face_normals
flip_tex_coords shape_index max_depth rr_depth hide_emitters sample_count seed stddev material
sampling_weight mis_compensation texture bitmap format srf shutter_open shutter_close
principal_point_offset_x principal_point_offset_y lambda up target origin value emitter bsdf
exterior interior medium sensor film sampler integrator srgb accel mipmap B C lobes p0 p1""".split()


def names_in(paths):
    """Property names used in XML scenes and string literals in manylight's loader."""
    out = set()
    for p in paths:
        for root, _, files in os.walk(p):
            for f in files:
                if f.endswith((".xml", ".rs")):
                    text = open(os.path.join(root, f), errors="replace").read()
                    out |= set(re.findall(r'name="([a-z][a-z0-9_]*)"', text))
                    out |= set(re.findall(r'"([a-z][a-z0-9_]{0,40})"', text))
    return out


# Extra dicts per plugin, for names Mitsuba reads only when another is present.
CONTEXTS = {
    "perspective": [{"fov": 45.0}, {"focal_length": "50mm"}],
    "thinlens": [{"fov": 45.0}, {"focal_length": "50mm"}],
    "conductor": [{"eta": 1.5, "k": 1.0}, {"material": "Au"}],
    "roughconductor": [{"eta": 1.5, "k": 1.0}, {"material": "Au"}, {"alpha_u": 0.1, "alpha_v": 0.2}],
    "roughdielectric": [{"alpha_u": 0.1, "alpha_v": 0.2}],
    "roughplastic": [{"alpha_u": 0.1, "alpha_v": 0.2}],
    "bitmap": [{"raw": True}],
}


def identifiers(path):
    text = subprocess.run(["strings", "-n", "2", path], capture_output=True, text=True).stdout
    return {w for w in text.split() if re.fullmatch(r"[a-z][a-z0-9_]{0,40}", w)}


def referenced(base, where, name):
    """Whether Mitsuba references `name` in the plugin at `where` in `base`, or in one of its
    CONTEXTS."""
    import copy
    target = base
    for k in where:
        target = target[k]
    for extra in [{}] + CONTEXTS.get(target["type"], []):
        if name in extra:
            return True
        d = copy.deepcopy(base)
        t = d
        for k in where:
            t = t[k]
        t.update(extra)
        if loads(d) and probe(d, t, name):
            return True
    return False


_loads = {}


def loads(d):
    """Whether dict `d` loads as it is (a context Mitsuba rejects says nothing about names)."""
    key = repr(d)
    if key not in _loads:
        try:
            mi.load_dict(d)
            _loads[key] = True
        except Exception:
            _loads[key] = False
    return _loads[key]


def probe(d, target, name):
    if name in target:
        return True
    target[name] = 1.0
    try:
        mi.load_dict(d)
        return True
    except Exception as e:
        msg = str(e)
        return not ("unreferenced propert" in msg and f'"{name}"' in msg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(ROOT, "crates", "scene", "src", "plugins", "mitsuba_names.rs"))
    args = ap.parse_args()
    common = (identifiers(os.path.join(MI, "libmitsuba.so")) | set(KNOWN)
              | names_in([os.path.join(ROOT, "scenes"), os.path.join(ROOT, "crates", "scene", "src"),
                          os.path.join(os.path.dirname(ROOT), "shared", "scenes")]))
    rows = []
    for kind, plugin, base, where in plugins():
        try:
            mi.load_dict(base)
        except Exception as e:
            print(f"{kind} {plugin}: skipped, its minimal dict does not load: {e}", file=sys.stderr)
            continue
        lib = os.path.join(MI, "plugins", f"{plugin}.so")
        cands = sorted(common | (identifiers(lib) if os.path.exists(lib) else set()))
        names = sorted(n for n in cands if referenced(base, where, n))
        target = base
        for k in where:
            target = target[k]
        # Not properties: the plugin name, the object id, and the base dict's own children.
        names = [n for n in names if n not in ("type", "id") and not isinstance(target.get(n), dict)]
        print(f"{kind} {plugin}: {len(names)} of {len(cands)}: {' '.join(names)}", file=sys.stderr)
        rows.append((kind, plugin, names))
    with open(args.out, "w") as f:
        f.write("//! The property names Mitsuba 3.9.1 references, per plugin manylight also reads: a name\n"
                "//! outside its plugin's list is an \"unreferenced property\" error in Mitsuba, and so here;\n"
                "//! a name in the list that manylight does not read is only a warning.\n//!\n"
                "//! Generated by `python3 scripts/mitsuba_property_names.py` (the `mitsuba` wheel, scalar_rgb:\n"
                "//! each candidate name loaded alone into the plugin); do not edit by hand.\n\n"
                "use crate::graph::Kind;\n\n"
                "/// The names Mitsuba 3 references in plugin `plugin` of kind `kind`, or `None` for a\n"
                "/// plugin it does not have (or that manylight reads whole: integrators, samplers).\n"
                "pub fn referenced(kind: Kind, plugin: &str) -> Option<&'static [&'static str]> {\n"
                "    REFERENCED\n"
                "        .iter()\n"
                "        .find(|(k, p, _)| *k == kind.tag() && *p == plugin)\n"
                "        .map(|(_, _, names)| *names)\n"
                "}\n\n"
                "/// (kind tag, plugin, sorted property names).\n"
                "const REFERENCED: &[(&str, &str, &[&str])] = &[\n")
        for kind, plugin, names in rows:
            f.write(f'    (\n        "{kind}",\n        "{plugin}",\n        &[\n')
            for n in names:
                f.write(f'            "{n}",\n')
            f.write("        ],\n    ),\n")
        f.write("];\n")


if __name__ == "__main__":
    main()
