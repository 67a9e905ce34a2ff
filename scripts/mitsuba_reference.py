#!/usr/bin/env python3
"""Mitsuba 3 reference render: the plain mean of independent passes (seeds 1000+i), written as
OUT.exr with the variance of that mean as OUT.var.exr and a JSON note as OUT.json.

    python scripts/mitsuba_reference.py SCENE OUT.exr --spp N [--pass-spp 512] -D resx=W -D resy=H

The scene's `spp` parameter is set to 1 and the passes carry the samples. The variant is
llvm_ad_rgb when it loads (needs DRJIT_LIBLLVM_PATH pointing at libLLVM-19.so), else scalar_rgb.
"""
import argparse, json, os, time

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--spp", type=int, required=True)
    ap.add_argument("--pass-spp", type=int, default=512)
    ap.add_argument("-D", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--variant", default=None)
    a = ap.parse_args()

    import mitsuba as mi

    variant = a.variant
    if variant is None:
        variant = "scalar_rgb"
        if os.environ.get("DRJIT_LIBLLVM_PATH") and "llvm_ad_rgb" in mi.variants():
            variant = "llvm_ad_rgb"
    mi.set_variant(variant)
    defines = dict(d.split("=", 1) for d in a.D)
    defines["spp"] = "1"
    scene = mi.load_file(a.scene, **defines)
    passes = max(1, a.spp // a.pass_spp)
    t0 = time.time()
    s = None
    s2 = None
    for i in range(passes):
        img = np.array(mi.render(scene, seed=1000 + i, spp=a.pass_spp), dtype=np.float64)[..., :3]
        s = img if s is None else s + img
        s2 = img * img if s2 is None else s2 + img * img
        print(f"pass {i + 1}/{passes}: {time.time() - t0:.1f} s", flush=True)
    seconds = time.time() - t0
    mean = s / passes
    # Variance of the mean of `passes` independent pass means.
    var = np.maximum(s2 / passes - mean * mean, 0.0) / max(passes - 1, 1)
    base = a.out[:-4] if a.out.endswith(".exr") else a.out
    mi.Bitmap(mean.astype(np.float32)).write(base + ".exr")
    mi.Bitmap(var.astype(np.float32)).write(base + ".var.exr")
    note = {
        "scene": a.scene,
        "renderer": f"Mitsuba {mi.__version__} {variant}",
        "integrator": "from the scene file",
        "spp": passes * a.pass_spp,
        "passes": passes,
        "defines": defines,
        "seconds": round(seconds, 1),
        "shape": list(mean.shape),
    }
    with open(base + ".json", "w") as f:
        json.dump(note, f, indent=1)


if __name__ == "__main__":
    main()
