#!/usr/bin/env python3
"""Instant-radiosity baselines against Mitsuba 3 references on the glossy scenes of scenes/.

    python3 scripts/vpl_acceptance.py [--vpls 256] [--max-passes 32] [--scenes spot-reflector,brushed-metal]

For each scene, at its reference's size (scenes/NAME/reference/ref-WxH.exr), it renders with
the `vpl` integrator and prints, from `manylight compare` against the reference:
  * the classic instant radiosity (--emission diffuse --clamp geometry): image-mean deficit;
  * full-BSDF VPLs without clamping: relMSE and the largest relative 8x8-block difference
    (the splotches);
  * relMSE against the number of passes (1, 2, 4, ...) for unclamped, --progressive
    (geometry clamp relaxed per pass) and --compensate (geometry clamp + Kollig-Keller).
Renders with the same seed share their first passes, so each row is one running average.
Builds nothing: run `cargo build --release -p manylight` first.
"""
import argparse, os, re, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "manylight")


def compare(img, ref):
    out = subprocess.run([BIN, "compare", img, ref], capture_output=True, text=True).stdout
    def grab(name):
        m = re.search(r"^" + re.escape(name) + r"\s+(\S+)", out, re.M)
        return float(m.group(1)) if m else float("nan")
    return {"relmse": grab("relMSE"), "mean": grab("bias, mean"), "block": grab("bias, 8×8 block")}


def render(scene, out, w, h, args, vpl_args):
    cmd = [BIN, "render", scene, "-o", out, "--width", str(w), "--height", str(h),
           "--seed", "7", "--quiet", "--integrator", "vpl", "--vpls", str(args.vpls)] + vpl_args
    t0 = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.time() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vpls", type=int, default=256)
    ap.add_argument("--max-passes", type=int, default=32)
    ap.add_argument("--scenes", default="spot-reflector,brushed-metal")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="vpl-acceptance-")
    for name in args.scenes.split(","):
        d = os.path.join(ROOT, "scenes", name)
        refs = [f for f in os.listdir(os.path.join(d, "reference")) if re.match(r"ref-\d+x\d+\.exr$", f)]
        if not refs:
            print(f"{name}: no reference", file=sys.stderr)
            continue
        ref = os.path.join(d, "reference", refs[0])
        w, h = map(int, re.match(r"ref-(\d+)x(\d+)", refs[0]).groups())
        scene = os.path.join(d, "scene.xml")
        print(f"\n## {name} ({w}x{h}, {args.vpls} light paths per pass, seed 7, 1 spp per pass)")
        out = os.path.join(tmp, f"{name}.exr")
        p = 16
        t = render(scene, out, w, h, args, ["--emission", "diffuse", "--clamp", "geometry", "--passes", str(p)])
        c = compare(out, ref)
        print(f"diffuse + geometry clamp, {p} passes: mean {100*c['mean']:+.1f}% vs reference, relMSE {c['relmse']:.4f} ({t:.0f} s)")
        t = render(scene, out, w, h, args, ["--emission", "full", "--clamp", "none", "--passes", "1"])
        c = compare(out, ref)
        print(f"full, no clamp, 1 pass: relMSE {c['relmse']:.4f}, largest 8x8-block difference {100*c['block']:.0f}%, mean {100*c['mean']:+.1f}%")
        modes = [("full, no clamp", ["--clamp", "none"]),
                 ("full, --progressive", ["--clamp", "geometry", "--progressive"]),
                 ("full, --compensate", ["--clamp", "geometry", "--compensate"])]
        counts = []
        n = 1
        while n <= args.max_passes:
            counts.append(n)
            n *= 2
        print("relMSE vs passes: " + " ".join(f"{n:>8}" for n in counts) + "   (mean at the last)")
        for label, extra in modes:
            row, last = [], None
            for n in counts:
                render(scene, out, w, h, args, ["--emission", "full", "--passes", str(n)] + extra)
                last = compare(out, ref)
                row.append(last["relmse"])
            print(f"{label:<22}" + " ".join(f"{v:8.4f}" for v in row) + f"   ({100*last['mean']:+.1f}%)")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
