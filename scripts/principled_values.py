#!/usr/bin/env python3
"""Mitsuba 3's `principled` and `principledthin` BSDF values and densities at fixed direction
pairs, for crates/render/tests/bsdf_properties.rs (which compares manylight's models with them).

Each row: configuration index, wo (Mitsuba's si.wi, the camera side) and wi (Mitsuba's wo), both
in the local frame; Mitsuba's eval (f·|cos θi|, three channels, radiance transport) and pdf.
The directions are drawn with a fixed-seed NumPy generator, half of them below the surface.
The configurations are listed in CONFIGS (the same list is in the Rust test, by index).

    DRJIT_LIBLLVM_PATH=... python3 scripts/principled_values.py \
        > crates/render/tests/data/principled_mitsuba.csv
"""
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")

CONFIGS = [
    {"type": "principled", "base_color": {"type": "rgb", "value": [0.8, 0.4, 0.2]}},
    {"type": "principled", "base_color": {"type": "rgb", "value": [0.9, 0.6, 0.3]},
     "metallic": 1.0, "roughness": 0.3, "anisotropic": 0.6},
    {"type": "principled", "base_color": {"type": "rgb", "value": [0.7, 0.9, 0.8]},
     "spec_trans": 0.8, "roughness": 0.35, "eta": 1.45},
    {"type": "principled", "base_color": {"type": "rgb", "value": [0.2, 0.3, 0.8]},
     "clearcoat": 1.0, "clearcoat_gloss": 0.7, "sheen": 0.8, "sheen_tint": 0.5,
     "flatness": 0.6, "roughness": 0.6},
    {"type": "principled", "base_color": {"type": "rgb", "value": [1.0, 1.0, 1.0]},
     "metallic": 0.7, "specular": 0.6, "roughness": 0.2, "spec_tint": 0.4, "anisotropic": 0.5,
     "sheen": 0.3, "sheen_tint": 0.2, "clearcoat": 0.6, "clearcoat_gloss": 0.3,
     "spec_trans": 0.4},
    {"type": "principledthin", "base_color": {"type": "rgb", "value": [0.3, 0.6, 0.9]},
     "spec_trans": 0.4, "diff_trans": 1.2, "roughness": 0.45, "sheen": 0.5},
    {"type": "principledthin", "base_color": {"type": "rgb", "value": [0.9, 0.5, 0.4]},
     "spec_trans": 0.7, "eta": 1.33, "roughness": 0.3, "anisotropic": 0.5, "spec_tint": 0.6,
     "flatness": 0.5, "diff_trans": 0.4, "sheen": 0.2, "sheen_tint": 0.8},
]


def direction(rng):
    z = rng.uniform(-1, 1)
    phi = rng.uniform(0, 2 * np.pi)
    r = np.sqrt(max(0.0, 1 - z * z))
    return [r * np.cos(phi), r * np.sin(phi), z]


def main():
    rng = np.random.default_rng(20261221)
    ctx = mi.BSDFContext()
    print("config,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,f_r,f_g,f_b,pdf")
    for k, cfg in enumerate(CONFIGS):
        bsdf = mi.load_dict(cfg)
        for n in range(300):
            wo = direction(rng)
            # Half the pairs on the same side (reflection), half on opposite sides.
            wi = direction(rng)
            if (n % 2 == 0) != (wo[2] * wi[2] > 0):
                wi[2] = -wi[2]
            si = mi.SurfaceInteraction3f()
            si.n = mi.Normal3f(0, 0, 1)
            si.sh_frame = mi.Frame3f(si.n)
            si.wi = mi.Vector3f(wo)
            f = bsdf.eval(ctx, si, mi.Vector3f(wi))
            pdf = bsdf.pdf(ctx, si, mi.Vector3f(wi))
            vals = [*wo, *wi, f[0], f[1], f[2], pdf]
            print(f"{k}," + ",".join(f"{float(v):.9e}" for v in vals))


if __name__ == "__main__":
    main()
