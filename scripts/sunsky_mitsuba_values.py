#!/usr/bin/env python3
"""Prints the radiance Mitsuba 3's `sunsky` emitter (scalar_rgb) returns for a few configurations
and directions, and the sun direction it derives from dates and places; the values in
crates/render/tests/sunsky.rs were printed by this script with the mitsuba 3.9.1 wheel.

    python3 scripts/sunsky_mitsuba_values.py
"""
import math

import mitsuba as mi

mi.set_variant("scalar_rgb")


def eval_dir(e, d):
    n = math.sqrt(sum(x * x for x in d))
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(*[-x / n for x in d])
    return list(e.eval(si))


def sun(el, az):
    el, az = math.radians(el), math.radians(az)
    return [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)]


def off_axis(s, angle, axis):
    """s rotated by `angle` radians towards the unit vector `axis` (perpendicular to s)."""
    return [math.cos(angle) * a + math.sin(angle) * b for a, b in zip(s, axis)]


def show(name, props, dirs):
    e = mi.load_dict(dict(type="sunsky", **props))
    print(f"// {name}: {props}")
    for d in dirs:
        d = [float(x) for x in d]
        v = [float(x) for x in eval_dir(e, d)]
        print(f"    ([{d[0]:.9f}, {d[1]:.9f}, {d[2]:.9f}], [{v[0]:.7e}, {v[1]:.7e}, {v[2]:.7e}]),")


s1 = sun(35, 40)
show("default", {"sun_direction": s1},
     [[0, 0, 1], [1, 0, 0.2], [-0.3, 0.8, 0.5], [0.2, -0.5, 0.05], s1, [0.3, 0.1, -0.2]])

s2 = sun(12, -70)
perp2 = [-math.sin(math.radians(-70)), math.cos(math.radians(-70)), 0.0]
show("turbid", {"sun_direction": s2, "turbidity": 6.5, "albedo": mi.ScalarColor3f(0.1, 0.5, 0.9),
                "sky_scale": 2.0, "sun_scale": 0.5, "sun_aperture": 2.0},
     [[0, 0, 1], [0.5, 0.5, 0.3], [0.0, -1.0, 0.3], s2, off_axis(s2, math.radians(0.9), perp2),
      off_axis(s2, math.radians(1.1), perp2)])

s3 = sun(50, 120)
perp3 = [-math.sin(math.radians(120)), math.cos(math.radians(120)), 0.0]
show("complex", {"sun_direction": s3, "complex_sun": True, "turbidity": 2.0},
     [s3, off_axis(s3, 0.8 * math.radians(0.5358 / 2), perp3), [0.1, 0.2, 0.9]])

for props in [{}, {"latitude": 48.8566, "longitude": 2.3522, "timezone": 1.0, "year": 2024,
                   "month": 3, "day": 21, "hour": 9.5, "minute": 12.0, "second": 30.0}]:
    e = mi.load_dict(dict(type="sunsky", **props))
    print(f"// date {props}: sun_direction {list(mi.traverse(e)['sun_direction'])}")
