#!/usr/bin/env python3
"""Throughput of manylight.distributed with two local Ray workers against the CLI on the same
render (cornell-box 128², path, 256 spp by default), alternating runs; prints the ratio
CLI time / Ray time (≥ 1: Ray as fast). Needs the Python package and ray installed.

    python3 scripts/ray_throughput.py [--cli target/release/manylight] [--runs 3]
"""

import argparse
import os
import subprocess
import tempfile
import time

import numpy as np
import ray

import manylight as ml
from manylight import distributed

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

p = argparse.ArgumentParser()
p.add_argument("--cli", default=os.path.join(ROOT, "target", "release", "manylight"))
p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell-box", "scene.xml"))
p.add_argument("--size", type=int, default=128)
p.add_argument("--spp", type=int, default=256)
p.add_argument("--workers", type=int, default=2)
p.add_argument("--runs", type=int, default=3)
a = p.parse_args()
out = os.path.join(tempfile.mkdtemp(), "cli.exr")


def cli():
    t = time.perf_counter()
    subprocess.run([a.cli, "render", a.scene, "-D", "integrator=path", "--width", str(a.size),
                    "--height", str(a.size), "--spp", str(a.spp), "--quiet", "-o", out],
                   check=True, capture_output=True)
    return time.perf_counter() - t


def on_ray():
    t = time.perf_counter()
    image = distributed.render(a.scene, workers=a.workers, defines={"integrator": "path"},
                               width=a.size, height=a.size, spp=a.spp)
    return time.perf_counter() - t, image


t0 = time.perf_counter()
ray.init(num_cpus=a.workers, include_dashboard=False, log_to_driver=False)
print(f"ray.init {time.perf_counter() - t0:.2f} s")
print(f"ray, first render (workers starting) {on_ray()[0]:.2f} s")
rows = []
for i in range(a.runs):
    c = cli()
    d, image = on_ray()
    rows.append((c, d))
    print(f"run {i}: cli {c:.2f} s, ray {a.workers} workers {d:.2f} s, ratio {c / d:.3f}")
cm, dm = np.median([r[0] for r in rows]), np.median([r[1] for r in rows])
print(f"median: cli {cm:.2f} s, ray {dm:.2f} s, throughput ratio {cm / dm:.3f}")
ref = ml.read_image(out)
rel = np.abs(image - ref) / np.maximum(np.abs(ref), 1e-6)
print(f"largest relative difference from the CLI image: {float(rel.max()):.3g}")
