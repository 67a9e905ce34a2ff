#!/usr/bin/env python3
"""Ray queries through manylight's BVH beside Embree 3 on the same rays: the yardstick of
issue 30 ("a BVH within 1.25x of Embree on the same rays").

For each scene it
  1. records the closest-hit and occlusion queries of a short path-traced render
     (`cargo run --release -p manylight --example dump_rays`, one thread) together with the
     scene's world-space triangles into a ray file (crates/render/src/accel/raydump.rs);
  2. traces that file through manylight's default BVH
     (`cargo bench -p render --bench embree_rays -- FILE`) and through Embree 3
     (crates/render/benches/embree_rays.c compiled here with `cc ... -lembree3`), single thread,
     each kind of query timed separately in thread CPU time;
  3. prints both rates, their ratio (ours / Embree) and whether the two found the same hits.
Each figure is the best of --rounds interleaved rounds (ours, Embree, ours, Embree, ...), each
round itself the median of 5 passes: on a shared machine the best round is the least disturbed.

Embree runs with RTC_SCENE_FLAG_ROBUST and RTC_BUILD_QUALITY_HIGH by default (the settings
closest to manylight's watertight test and BVH built once for an offline render);
--embree-flags "" gives Embree's defaults. When Embree 3 (Debian's libembree-dev) or a C
compiler is missing, the script says so and exits with status 0: nothing is compared.

Usage: python3 scripts/embree_rays.py [--rounds 3] [--scenes cornell-box,veach-bidir,living-room]
                                      [--keep DIR] [--embree-flags "robust high"]
"""

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"

# name: (scene file, dump_rays arguments)
SCENES = {
    "cornell-box": (
        ROOT / "scenes/cornell-box/scene.xml",
        ["--width", "128", "--height", "128", "--spp", "8", "--max-depth", "8"],
    ),
    "veach-bidir": (
        SHARED / "scenes/veach-bidir/scene.xml",
        ["--width", "128", "--height", "128", "--spp", "4", "--max-depth", "8"],
    ),
    "living-room": (
        SHARED / "scenes/living-room/scene-mitsuba3.xml",
        ["--width", "160", "--height", "90", "--spp", "8"],
    ),
}


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, cwd=ROOT, **kw)


def parse(line):
    """`KIND FILE key=value ...` -> dict."""
    parts = line.split()
    out = {"who": parts[0], "file": parts[1]}
    for p in parts[2:]:
        k, v = p.split("=", 1)
        out[k] = v
    return out


def build_embree(tmp):
    """Compiles embree_rays.c; returns the executable or None (with the reason printed)."""
    cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if cc is None:
        print("embree_rays: no C compiler (cc) found; skipped")
        return None
    exe = tmp / "embree_rays"
    src = ROOT / "crates/render/benches/embree_rays.c"
    r = subprocess.run([cc, "-O2", str(src), "-lembree3", "-o", str(exe)],
                       text=True, capture_output=True)
    if r.returncode != 0:
        print("embree_rays: Embree 3 not found (apt-get install libembree-dev); skipped")
        print("  " + r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "")
        return None
    return exe


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--keep", help="directory to keep the ray files in")
    ap.add_argument("--embree-flags", default="robust high")
    args = ap.parse_args()

    tmp = Path(tempfile.mkdtemp(prefix="embree_rays."))
    try:
        exe = build_embree(tmp)
        if exe is None:
            return 0
        ray_dir = Path(args.keep) if args.keep else tmp
        ray_dir.mkdir(parents=True, exist_ok=True)
        print("building dump_rays and the embree_rays bench ...", flush=True)
        run(["cargo", "build", "--release", "-q", "-p", "manylight", "--example", "dump_rays"])
        run(["cargo", "bench", "-q", "-p", "render", "--bench", "embree_rays", "--no-run"])
        files = []
        for name in args.scenes.split(","):
            if name not in SCENES:
                sys.exit(f"unknown scene {name} (known: {', '.join(SCENES)})")
            scene, dump_args = SCENES[name]
            if not scene.exists():
                print(f"{name}: {scene} not found; skipped")
                continue
            out = ray_dir / f"{name}.rays"
            r = run([str(ROOT / "target/release/examples/dump_rays"), str(scene), str(out)]
                    + dump_args)
            print(r.stdout.strip())
            files.append((name, out))
        if not files:
            return 0
        best = {}
        flags = args.embree_flags.split()
        for _ in range(args.rounds):
            for name, f in files:
                ours = run(["cargo", "bench", "-q", "-p", "render", "--bench", "embree_rays",
                            "--", str(f)]).stdout
                theirs = run([str(exe), str(f)] + flags).stdout
                for line in (ours + theirs).splitlines():
                    if not line.startswith(("ours ", "embree ")):
                        continue
                    d = parse(line)
                    key = (name, d["who"])
                    prev = best.get(key)
                    if prev is None:
                        best[key] = d
                    else:
                        for k in ("closest_mrays", "occluded_mrays"):
                            prev[k] = str(max(float(prev[k]), float(d[k])))
        print(f"\nsingle thread, Mrays/s (thread CPU time), best of {args.rounds} rounds; "
              f"Embree 3 flags: {' '.join(flags) or 'default'}")
        print("| scene | triangles | rays (closest / occlusion) | query | manylight | Embree 3 "
              "| manylight / Embree | same hits |")
        print("|---|---|---|---|---|---|---|---|")
        for name, _ in files:
            o, e = best.get((name, "ours")), best.get((name, "embree"))
            if o is None or e is None:
                print(f"| {name} | (a side printed nothing) |")
                continue
            for q in ("closest", "occluded"):
                a, b = float(o[q + "_mrays"]), float(e[q + "_mrays"])
                ha, hb = int(o[q + "_hits"]), int(e[q + "_hits"])
                # Robust and non-robust edge handling may differ on a handful of rays that graze
                # a shared edge; more than 0.01% means the two traced different things.
                same = "yes" if abs(ha - hb) <= max(1, int(1e-4 * int(o[q]))) else f"NO ({ha} vs {hb})"
                if ha != hb and same == "yes":
                    same = f"yes ({ha} vs {hb})"
                print(f"| {name} | {o['tris']} | {o['closest']} / {o['occluded']} | {q} "
                      f"| {a:.2f} | {b:.2f} | {a / b:.2f} | {same} |")
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
