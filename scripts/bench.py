#!/usr/bin/env python3
"""Renderer benchmark: manylight's path tracer against Mitsuba 3, whole process, same files.

    python3 scripts/bench.py [--runs 3] [--rows cornell-box,veach-bidir,living-room,kitchen-1m]
                             [--no-mitsuba] [--embree] [--vsl] [--scale 1.0]

Each row renders one scene at fixed settings with both renderers, as a user would run them:
one process each (load, build, render, write an EXR), wall time measured from outside, runs
interleaved (manylight, Mitsuba, manylight, Mitsuba, ...), so that both see the same machine
load; the ratio is median(manylight) / median(Mitsuba) (below 1: manylight faster). Mitsuba 3 is
the `mitsuba` wheel's `llvm_ad_rgb` variant (DRJIT_LIBLLVM_PATH must name libLLVM-19.so; it is
looked for in /usr/lib if unset), its kernel compilation included as in any fresh process.

The rows (issue 30's table):
  cornell-box  scenes/cornell-box/scene.xml, 256x256, 256 spp, max_depth 8
  veach-bidir  ../shared/scenes/veach-bidir/scene.xml, 256x256, 64 spp
  living-room  ../shared/scenes/living-room/scene-mitsuba3.xml, 320x180, 64 spp
  kitchen-1m   the >= 1 M-triangle scene of scripts/make_big_scene.py (made on first use in
               target/bench-scenes/kitchen-1m), 160x90, 256 spp
and a loading row: `manylight info` on kitchen-1m against a Mitsuba process that imports the
wheel and calls `load_file` (both whole processes; Mitsuba's `load_file` alone is printed too).

manylight's own split (load, BVH build, render seconds, rays/s) comes from `--stats` of the
same runs. `--embree` also runs scripts/embree_rays.py (ray throughput of our BVH and Embree's on
the same rays) where it exists; `--vsl` runs `cargo bench -p virtual-lights --bench vpl` for the
VSL evaluations/s. `--scale` multiplies every row's spp (0.25 for a quick look).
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
KITCHEN = ROOT / "target/bench-scenes/kitchen-1m"

# name: (scene path, width, height, spp, defines)
ROWS = {
    "cornell-box": (ROOT / "scenes/cornell-box/scene.xml", 256, 256, 256,
                    {"integrator": "path", "max_depth": "8"}),
    "veach-bidir": (SHARED / "scenes/veach-bidir/scene.xml", 256, 256, 64, {"integrator": "path"}),
    "living-room": (SHARED / "scenes/living-room/scene-mitsuba3.xml", 320, 180, 64, {}),
    "kitchen-1m": (KITCHEN / "scene.xml", 160, 90, 256, {}),
}

# One Mitsuba process: import, load (resx/resy/spp as defines, as the scenes declare them),
# render, write; prints its phases as JSON on the last line.
MITSUBA_PROCESS = r"""
import json, sys, time
t0 = time.perf_counter()
import mitsuba as mi
mi.set_variant("llvm_ad_rgb")
t1 = time.perf_counter()
scene_path, out, spp, seed, load_only = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5] == "1"
defines = dict(a.split("=", 1) for a in sys.argv[6:])
scene = mi.load_file(scene_path, **defines)
t2 = time.perf_counter()
if not load_only:
    img = mi.render(scene, spp=spp, seed=seed)
    mi.util.write_bitmap(out, img)
t3 = time.perf_counter()
print(json.dumps({"import_s": t1 - t0, "load_s": t2 - t1, "render_write_s": t3 - t2}))
"""


def llvm_env():
    env = dict(os.environ)
    if "DRJIT_LIBLLVM_PATH" not in env:
        for cand in ["/usr/lib/x86_64-linux-gnu/libLLVM-19.so", "/usr/lib/aarch64-linux-gnu/libLLVM-19.so"]:
            if os.path.exists(cand):
                env["DRJIT_LIBLLVM_PATH"] = cand
    return env


def mitsuba_available(python):
    probe = "import mitsuba as mi; mi.set_variant('llvm_ad_rgb')"
    r = subprocess.run([python, "-c", probe], env=llvm_env(), capture_output=True, text=True)
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["?"])[-1]
        print(f"note: Mitsuba 3 llvm_ad_rgb unavailable with {python} ({last}); its columns stay empty",
              file=sys.stderr)
        return False
    return True


def timed(cmd, env=None):
    t = time.perf_counter()
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(map(str, cmd))}\n{r.stderr[-2000:]}")
    return wall, r.stdout


def manylight_render(binary, scene, w, h, spp, defines, seed, tmp):
    stats = Path(tmp) / "stats.json"
    cmd = [str(binary), "render", str(scene), "-o", str(Path(tmp) / "ml.exr"), "--width", str(w),
           "--height", str(h), "--spp", str(spp), "--seed", str(seed), "--stats", str(stats), "--quiet"]
    for k, v in defines.items():
        cmd += ["-D", f"{k}={v}"]
    wall, _ = timed(cmd)
    return wall, json.loads(stats.read_text())


def mitsuba_run(python, scene, w, h, spp, defines, seed, tmp, load_only=False):
    d = dict(defines, resx=str(w), resy=str(h), spp=str(spp))
    cmd = [python, "-c", MITSUBA_PROCESS, str(scene), str(Path(tmp) / "mi.exr"), str(spp), str(seed),
           "1" if load_only else "0"] + [f"{k}={v}" for k, v in d.items()]
    wall, out = timed(cmd, env=llvm_env())
    return wall, json.loads(out.strip().splitlines()[-1])


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--rows", default=",".join(ROWS))
    ap.add_argument("--scale", type=float, default=1.0, help="multiplies every row's spp")
    ap.add_argument("--no-mitsuba", action="store_true")
    ap.add_argument("--python", default=os.environ.get("MITSUBA_PYTHON", sys.executable),
                    help="the Python with the mitsuba wheel (default: this one, or $MITSUBA_PYTHON)")
    ap.add_argument("--embree", action="store_true")
    ap.add_argument("--vsl", action="store_true")
    args = ap.parse_args()

    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "manylight"], cwd=ROOT, check=True)
    binary = ROOT / "target/release/manylight"
    rows = [r for r in args.rows.split(",") if r]
    for r in rows:
        if r not in ROWS:
            sys.exit(f"unknown row {r!r}; rows: {', '.join(ROWS)}")
    if "kitchen-1m" in rows and not (KITCHEN / "scene.xml").exists():
        print("making target/bench-scenes/kitchen-1m (once) ...", file=sys.stderr)
        subprocess.run([sys.executable, str(ROOT / "scripts/make_big_scene.py"), "--out", str(KITCHEN)],
                       check=True, stdout=subprocess.DEVNULL)
    with_mitsuba = not args.no_mitsuba and mitsuba_available(args.python)

    print(f"{'row':<12} {'settings':<20} {'manylight s':>11} {'mitsuba s':>10} {'ratio':>6}"
          f" {'load s':>7} {'bvh s':>6} {'render s':>8} {'Mrays/s':>8} {'mi load s':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in rows:
            scene, w, h, spp, defines = ROWS[name]
            if not scene.exists():
                print(f"{name:<12} {scene} absent; skipped")
                continue
            spp = max(1, round(spp * args.scale))
            ours, theirs, stats, mi_phases = [], [], [], []
            for i in range(args.runs):
                wall, s = manylight_render(binary, scene, w, h, spp, defines, i + 1, tmp)
                ours.append(wall)
                stats.append(s)
                if with_mitsuba:
                    wall, p = mitsuba_run(args.python, scene, w, h, spp, defines, i + 1, tmp)
                    theirs.append(wall)
                    mi_phases.append(p)
            m_ours, m_theirs = med(ours), med(theirs)
            ratio = f"{m_ours / m_theirs:6.2f}" if theirs else f"{'-':>6}"
            mit = f"{m_theirs:10.2f}" if theirs else f"{'-':>10}"
            mi_load = f"{med([p['load_s'] for p in mi_phases]):9.2f}" if mi_phases else f"{'-':>9}"
            rays = med([(s["closest_rays"] + s["shadow_rays"]) / s["render_s"] for s in stats]) / 1e6
            print(f"{name:<12} {f'{w}x{h} {spp} spp':<20} {m_ours:11.2f} {mit} {ratio}"
                  f" {med([s['load_s'] for s in stats]):7.2f} {med([s['build_s'] for s in stats]):6.2f}"
                  f" {med([s['render_s'] for s in stats]):8.2f} {rays:8.2f} {mi_load}", flush=True)

        if (KITCHEN / "scene.xml").exists():
            ours, theirs, mi_load = [], [], []
            for _ in range(args.runs):
                ours.append(timed([str(binary), "info", str(KITCHEN / "scene.xml")])[0])
                if with_mitsuba:
                    wall, p = mitsuba_run(args.python, KITCHEN / "scene.xml", 160, 90, 1, {}, 1, tmp,
                                          load_only=True)
                    theirs.append(wall)
                    mi_load.append(p["load_s"])
            line = f"{'loading':<12} {'kitchen-1m info':<20} {med(ours):11.2f}"
            if theirs:
                line += (f" {med(theirs):10.2f} {med(ours) / med(theirs):6.2f}   (Mitsuba: import + load_file;"
                         f" load_file alone {med(mi_load):.2f} s, ratio to it {med(ours) / med(mi_load):.2f})")
            print(line)

    print(f"(whole process, median of {args.runs} interleaved runs, {os.cpu_count()} cores;"
          f" manylight load/bvh/render and rays/s from its --stats; mi load s: Mitsuba's load_file)")
    if args.embree:
        script = ROOT / "scripts/embree_rays.py"
        if script.exists():
            subprocess.run([sys.executable, str(script)], cwd=ROOT)
        else:
            print("note: scripts/embree_rays.py absent; no Embree comparison", file=sys.stderr)
    if args.vsl:
        subprocess.run(["cargo", "bench", "-p", "virtual-lights", "--bench", "vpl"], cwd=ROOT)


if __name__ == "__main__":
    main()
