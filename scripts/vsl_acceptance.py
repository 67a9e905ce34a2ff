#!/usr/bin/env python3
"""Virtual spherical lights against the instant-radiosity baselines, on the glossy scenes of
scenes/ and on staircase2 and veach-bidir from ../shared, each at its Mitsuba 3 reference's size.

    python3 scripts/vsl_acceptance.py [--vpls 256] [--spp 8] [--scenes a,b,...] [--reports docs/results]
                                      [--vsl-options "--gather mrcs --columns 128"] [--vsl-spp 32]
                                      [--vpl-options "..."] [--images DIR]

For every scene it renders, all with the same seed (--seed, default 7):
  * `vsl` with N light paths (one pass, with --vsl-options and --vsl-spp camera samples per
    pixel, default --spp), timed: T (render time, loading excluded);
  * for each of `vpl --emission diffuse --clamp geometry` (the classic instant radiosity) and
    `vpl --emission full --clamp none`, with --vpl-options:
      - the same N light paths, one pass of --spp camera samples: render time t;
      - the same N light paths and the same time: one pass of --spp · T / t camera samples
        (the acceptance's comparison: only camera noise differs from the line above);
      - the same time with more light paths: passes of N paths and --spp samples, as many as
        the pass count whose time is the closest to T (`--passes 100000 --time-limit T + t/2`);
and prints relMSE, the 99.9th percentile of per-pixel relative error and the image-mean bias of
each against the reference (`manylight compare --json`), with render times, and writes a
side-by-side HTML report per scene (`manylight report`: reference, clamped VPL, full VPL, VSL,
error maps; the VPL images at the same paths and time).
Builds nothing: run `cargo build --release -p manylight` first.
"""
import argparse, json, os, re, shlex, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "manylight")
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
SEED = 7


def locate(name):
    """(scene file, reference exr) for a bundled or a shared scene."""
    bundled = os.path.join(ROOT, "scenes", name)
    if os.path.isdir(bundled):
        scene, refdir = os.path.join(bundled, "scene.xml"), os.path.join(bundled, "reference")
    else:
        scene = os.path.join(SHARED, "scenes", name, "scene.xml")
        refdir = os.path.join(SHARED, "references", name)
    if not (os.path.isfile(scene) and os.path.isdir(refdir)):
        return None
    refs = sorted(f for f in os.listdir(refdir) if re.match(r"ref-\d+x\d+\.exr$", f))
    return (scene, os.path.join(refdir, refs[0])) if refs else None


def render(scene, out, w, h, n_paths, extra, spp):
    """Renders passes of `spp` camera samples per pixel (as many as `--passes` in `extra`, else
    one); returns (render seconds from --stats, loading excluded; passes done)."""
    passes = int(extra[extra.index("--passes") + 1]) if "--passes" in extra else 1
    cmd = [BIN, "render", scene, "-o", out, "--width", str(w), "--height", str(h),
           "--spp", str(spp * passes),
           "--seed", str(SEED), "--quiet", "--vpls", str(n_paths), "--stats", out + ".json"] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    stats = json.load(open(out + ".json"))
    return stats["render_s"], stats.get("spp", spp) // spp


def metrics(img, ref):
    out = subprocess.run([BIN, "compare", img, ref, "--json"], capture_output=True, text=True,
                         check=True).stdout
    m = json.loads(out)
    return m["relmse"], m["rel_error_p999"], m["bias"]["mean"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vpls", type=int, default=256)
    ap.add_argument("--spp", type=int, default=8, help="camera samples per pixel per pass")
    ap.add_argument("--scenes", default="spot-reflector,brushed-metal,textured-light,veach-mis,staircase2,veach-bidir")
    ap.add_argument("--reports", default=None, help="folder for the HTML reports")
    ap.add_argument("--vsl-options", default="", help="extra render flags of the vsl run")
    ap.add_argument("--images", default=None,
                    help="folder to keep the rendered EXRs in (default: a temporary one)")
    ap.add_argument("--vsl-spp", type=int, default=None,
                    help="camera samples per pixel of the vsl run (default --spp)")
    ap.add_argument("--vpl-options", default="", help="extra render flags of every vpl run")
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    global SEED
    SEED = args.seed
    tmp = args.images or tempfile.mkdtemp(prefix="vsl-acceptance-")
    os.makedirs(tmp, exist_ok=True)
    vsl_spp = args.vsl_spp or args.spp
    print(f"{args.vpls} light paths per pass, seed {SEED}, vsl options '{args.vsl_options}', vpl options '{args.vpl_options}'; "
          "render seconds (loading excluded); relMSE / p99.9 rel. error / mean bias vs Mitsuba 3")
    print(f"{'scene':<15} {'method':<44} {'passes':>6} {'spp':>5} {'s':>7} {'relMSE':>9} {'p99.9':>8} {'bias':>7}")
    for name in args.scenes.split(","):
        found = locate(name)
        if not found:
            print(f"{name}: scene or reference missing, skipped", file=sys.stderr)
            continue
        scene, ref = found
        w, h = map(int, re.search(r"ref-(\d+)x(\d+)", ref).groups())
        base = os.path.join(tmp, name if SEED == 7 else f"{name}-seed{SEED}")
        runs = []
        vsl_extra = ["--integrator", "vsl"] + shlex.split(args.vsl_options)
        t_vsl, _ = render(scene, base + "-vsl.exr", w, h, args.vpls, vsl_extra, vsl_spp)
        runs.append(("vsl", "VSL", base + "-vsl.exr", t_vsl, 1, vsl_spp))
        vpl_extra = shlex.split(args.vpl_options)
        diffuse = ["--integrator", "vpl", "--emission", "diffuse", "--clamp", "geometry"] + vpl_extra
        full = ["--integrator", "vpl", "--emission", "full", "--clamp", "none"] + vpl_extra
        for key, label, extra in [("vpl-diffuse", "VPL diffuse + geometry clamp", diffuse),
                                  ("vpl-full", "VPL full BSDF, unclamped", full)]:
            out = f"{base}-{key}.exr"
            t, p = render(scene, out, w, h, args.vpls, extra, args.spp)
            runs.append((key, label + ", same paths", out, t, p, args.spp))
            # The same light paths and the same time: camera samples scaled by T / t.
            spp_t = max(args.spp, round(args.spp * t_vsl / t))
            out_s = f"{base}-{key}-spp.exr"
            ts, _ = render(scene, out_s, w, h, args.vpls, extra, spp_t)
            runs.append((key + "-spp", label + ", same paths+time", out_s, ts, 1, spp_t))
            # More light paths in the same time: the pass count whose time is the closest to T.
            out_t = f"{base}-{key}-time.exr"
            tt, p = render(scene, out_t, w, h, args.vpls,
                           extra + ["--passes", "100000", "--time-limit", f"{t_vsl + t / 2:.2f}"],
                           args.spp)
            runs.append((key + "-time", label + ", same time, more paths", out_t, tt, p, args.spp))
        for key, label, img, t, p, spp in runs:
            rel, p999, bias = metrics(img, ref)
            print(f"{name:<15} {label:<44} {p:>6} {spp:>5} {t:>7.1f} {rel:>9.4f} {p999:>8.3f} {100*bias:>+6.1f}%")
        sys.stdout.flush()
        if args.reports:
            os.makedirs(args.reports, exist_ok=True)
            pick = {k: (img, t) for k, _, img, t, _, _ in runs}
            labelled = [(pick["vpl-diffuse-spp"], "VPL diffuse+clamp (same paths and time)"),
                        (pick["vpl-full-spp"], "VPL full (same paths and time)"),
                        (pick["vsl"], "VSL")]
            subprocess.run([BIN, "report", "--reference", ref, "-o",
                            os.path.join(args.reports, f"{name}.html"),
                            "--title", f"{name}: instant radiosity vs virtual spherical lights",
                            "--times", ",".join(f"{l}={t:.1f}" for (_, t), l in labelled)]
                           + [f"{img}:{l}" for (img, _), l in labelled], check=True,
                           stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    main()
