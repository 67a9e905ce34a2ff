#!/usr/bin/env python3
"""Mitsuba 3's `roughplastic` and `plastic` BSDF values and densities at fixed direction pairs,
for crates/render/tests/bsdf_layered_properties.rs (`rough_plastic_matches_mitsuba_values`).

Each row: configuration index, wo (Mitsuba's si.wi, the camera side) and wi (Mitsuba's wo), both
in the local frame; Mitsuba's eval (f·cos θi, three channels) and pdf. The directions are drawn
with a fixed-seed NumPy generator; one pair in eight has a direction below the surface (where
both are 0). The configurations are listed in CONFIGS (the same list is in the Rust test, by
index): distributions, roughnesses, `sample_visible`, `nonlinear`, int_ior/ext_ior (η above and
below 1) and a specular_reflectance. For `plastic` only the base layer has a value (the coating
is a delta lobe, 0 in eval).

    python3 scripts/roughplastic_values.py > crates/render/tests/data/roughplastic_mitsuba.csv

(`python3` with the `mitsuba` 3.9.1 wheel installed; the `scalar_rgb` variant needs no LLVM.
The CSV in the repository was made with Mitsuba 3.9.1 and NumPy's PCG64 default_rng.)
"""
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_rgb")


def rgb(r, g, b):
    return {"type": "rgb", "value": [r, g, b]}


CONFIGS = [
    # 0: the sphere of the issue: GGX α 0.2, defaults otherwise.
    {"type": "roughplastic", "distribution": "ggx", "alpha": 0.2,
     "diffuse_reflectance": rgb(0.1, 0.25, 0.6)},
    # 1: all defaults (Beckmann α 0.1, polypropylene over air).
    {"type": "roughplastic", "diffuse_reflectance": rgb(0.5, 0.5, 0.5)},
    # 2: rough GGX, nonlinear.
    {"type": "roughplastic", "distribution": "ggx", "alpha": 0.5, "nonlinear": True,
     "diffuse_reflectance": rgb(0.8, 0.3, 0.1)},
    # 3: Beckmann α 0.3, other indices, a specular_reflectance.
    {"type": "roughplastic", "distribution": "beckmann", "alpha": 0.3, "int_ior": 1.7,
     "ext_ior": 1.33, "specular_reflectance": rgb(0.7, 0.7, 0.7),
     "diffuse_reflectance": rgb(0.2, 0.6, 0.4)},
    # 4: GGX without visible-normal sampling (only the density changes).
    {"type": "roughplastic", "distribution": "ggx", "alpha": 0.3, "sample_visible": False,
     "diffuse_reflectance": rgb(0.6, 0.6, 0.2)},
    # 5: η < 1 (the coating is optically thinner than the outside).
    {"type": "roughplastic", "distribution": "ggx", "alpha": 0.25, "int_ior": 1.0,
     "ext_ior": 1.4, "diffuse_reflectance": rgb(0.3, 0.5, 0.7)},
    # 6: very rough Beckmann, nonlinear, high index.
    {"type": "roughplastic", "distribution": "beckmann", "alpha": 0.8, "int_ior": 2.0,
     "nonlinear": True, "diffuse_reflectance": rgb(0.9, 0.9, 0.9)},
    # 7, 8: smooth plastic, linear and nonlinear.
    {"type": "plastic", "diffuse_reflectance": rgb(0.1, 0.25, 0.6)},
    {"type": "plastic", "int_ior": 1.6, "nonlinear": True,
     "diffuse_reflectance": rgb(0.7, 0.4, 0.2)},
]


def direction(rng, upper):
    z = rng.uniform(0, 1) if upper else rng.uniform(-1, 0)
    phi = rng.uniform(0, 2 * np.pi)
    r = np.sqrt(max(0.0, 1 - z * z))
    return [r * np.cos(phi), r * np.sin(phi), z]


def main():
    rng = np.random.default_rng(20261221)
    ctx = mi.BSDFContext()
    print("config,wo_x,wo_y,wo_z,wi_x,wi_y,wi_z,f_r,f_g,f_b,pdf")
    for k, cfg in enumerate(CONFIGS):
        bsdf = mi.load_dict(cfg)
        for n in range(200):
            wo = direction(rng, n % 8 != 3)
            wi = direction(rng, n % 8 != 5)
            # Every fourth pair near the mirror direction, where the coating's lobe dominates.
            if n % 4 == 1 and wo[2] > 0:
                wi = list(np.array([-wo[0], -wo[1], wo[2]]) + rng.normal(0, 0.15, 3))
                wi[2] = abs(wi[2])
                wi = list(np.array(wi) / np.linalg.norm(wi))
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
