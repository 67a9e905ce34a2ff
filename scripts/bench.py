#!/usr/bin/env python3
"""Renderer benchmark: manylight's path tracer beside Mitsuba 3 on the same scenes.

For each scene (cornell-box and veach-bidir at 256x256 by default) it prints load and BVH-build
seconds, samples/s, closest-hit and shadow rays/s (as counted inside the path tracer) for
manylight, and, when the `mitsuba` wheel is importable with the `llvm_ad_rgb` variant, Mitsuba 3's
samples/s on the same scene, size, spp and max_depth, measured in the same run, with the ratio.
Each figure is the median of --runs runs (Mitsuba after one warm-up run that compiles its kernels).

Usage: python3 scripts/bench.py [--spp 64] [--runs 3] [--size 256] [--threads N] [--no-mitsuba]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"


def scenes():
    out = [("cornell-box", ROOT / "scenes/cornell-box/scene.xml")]
    bidir = SHARED / "scenes/veach-bidir/scene.xml"
    if bidir.exists():
        out.append(("veach-bidir", bidir))
    else:
        print(f"note: {bidir} absent; veach-bidir skipped", file=sys.stderr)
    return out


def max_depth_of(path):
    # The scenes declare <default name="max_depth" value="..."/>; read it so both renderers use it.
    import re
    m = re.search(r'<default\s+name="max_depth"\s+value="(-?\d+)"', path.read_text())
    return int(m.group(1)) if m else -1


def run_manylight(binary, scene, size, spp, threads, runs):
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(runs):
            stats = Path(tmp) / f"s{i}.json"
            cmd = [str(binary), "render", str(scene), "-o", str(Path(tmp) / "out.exr"),
                   "--width", str(size), "--height", str(size), "--spp", str(spp),
                   "--seed", str(i), "--stats", str(stats), "--quiet"]
            if threads:
                cmd += ["--threads", str(threads)]
            subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
            results.append(json.loads(stats.read_text()))
    med = lambda key: statistics.median(r[key] for r in results)
    return {
        "load_s": med("load_s"),
        "build_s": med("build_s"),
        "render_s": med("render_s"),
        "samples_per_s": statistics.median(r["width"] * r["height"] * r["spp"] / r["render_s"] for r in results),
        "closest_per_s": statistics.median(r["closest_rays"] / r["render_s"] for r in results),
        "shadow_per_s": statistics.median(r["shadow_rays"] / r["render_s"] for r in results),
    }


def run_mitsuba(scene, size, spp, max_depth, runs):
    try:
        if "DRJIT_LIBLLVM_PATH" not in os.environ:
            for cand in ["/usr/lib/x86_64-linux-gnu/libLLVM-19.so", "/usr/lib/aarch64-linux-gnu/libLLVM-19.so"]:
                if os.path.exists(cand):
                    os.environ["DRJIT_LIBLLVM_PATH"] = cand
        import mitsuba as mi
        mi.set_variant("llvm_ad_rgb")
    except Exception as e:  # noqa: BLE001 - any import/variant failure means "not available"
        print(f"note: Mitsuba 3 llvm_ad_rgb unavailable ({e}); its column is left empty", file=sys.stderr)
        return None
    s = mi.load_file(str(scene), resx=size, resy=size, spp=spp, max_depth=max_depth, integrator="path")
    mi.render(s, spp=spp, seed=0)  # warm-up: compiles and caches the kernels
    times = []
    for i in range(runs):
        t = time.perf_counter()
        img = mi.render(s, spp=spp, seed=i + 1)
        import drjit as dr
        dr.eval(img)
        dr.sync_thread()
        times.append(time.perf_counter() - t)
    t = statistics.median(times)
    return {"render_s": t, "samples_per_s": size * size * spp / t}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--no-mitsuba", action="store_true")
    args = ap.parse_args()

    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "manylight"], cwd=ROOT, check=True)
    binary = ROOT / "target/release/manylight"
    print(f"{'scene':<12} {'load s':>7} {'bvh s':>7} {'Msamples/s':>11} {'Mclosest/s':>11} {'Mshadow/s':>10}"
          f" {'mitsuba Msamples/s':>19} {'ratio':>6}")
    for name, scene in scenes():
        depth = max_depth_of(scene)
        ours = run_manylight(binary, scene, args.size, args.spp, args.threads, args.runs)
        theirs = None if args.no_mitsuba else run_mitsuba(scene, args.size, args.spp, depth, args.runs)
        mit = f"{theirs['samples_per_s'] / 1e6:19.3f}" if theirs else f"{'-':>19}"
        ratio = f"{ours['samples_per_s'] / theirs['samples_per_s']:6.2f}" if theirs else f"{'-':>6}"
        print(f"{name:<12} {ours['load_s']:7.3f} {ours['build_s']:7.3f} {ours['samples_per_s'] / 1e6:11.3f}"
              f" {ours['closest_per_s'] / 1e6:11.3f} {ours['shadow_per_s'] / 1e6:10.3f} {mit} {ratio}")
    print(f"({args.size}x{args.size}, {args.spp} spp, scene max_depth, median of {args.runs} runs;"
          f" {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
