#!/usr/bin/env python3
"""Virtual spherical lights against the instant-radiosity baselines, on the glossy scenes of
scenes/ and on staircase2 and veach-bidir from ../shared, each at its Mitsuba 3 reference's size.

    python3 scripts/vsl_acceptance.py [--vpls 256] [--spp 8] [--scenes a,b,...] [--reports docs/results]
                                      [--vsl-options "--gather mrcs --columns 128"] [--vsl-spp 32]

For every scene it renders, all with seed 7 and --spp camera samples per pixel per pass (so
that camera noise does not hide the differences between the light models):
  * `vsl` with N light paths (one pass, with --vsl-options and --vsl-spp camera samples per
    pixel, default --spp: a VSL's cone integral is averaged over camera samples as well, so
    fewer cone samples and more camera samples can be the better use of its time), timed: T;
  * at the same N light paths (one pass): `vpl --emission diffuse --clamp geometry` (the classic
    instant radiosity) and `vpl --emission full --clamp none`;
  * at about the same time: both `vpl` variants with as many passes of N paths as fit in T
    plus half of their one-pass time t (`--passes 100000 --time-limit T+t/2`), i.e. the pass
    count whose time is the closest to T.
and prints relMSE, the 99.9th percentile of per-pixel relative error and the image-mean bias of
each against the reference (`manylight compare --json`), with times, and writes a side-by-side
HTML report per scene (`manylight report`: reference, clamped VPL, full VPL, VSL, error maps).
Builds nothing: run `cargo build --release -p manylight` first.
"""
import argparse, json, os, re, shlex, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "manylight")
SHARED = os.path.join(os.path.dirname(ROOT), "shared")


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
    cmd = [BIN, "render", scene, "-o", out, "--width", str(w), "--height", str(h), "--spp", str(spp),
           "--seed", "7", "--quiet", "--vpls", str(n_paths), "--stats", out + ".json"] + extra
    t0 = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    secs = time.time() - t0
    passes = json.load(open(out + ".json")).get("spp", spp) // spp
    return secs, passes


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
    args = ap.parse_args()
    tmp = args.images or tempfile.mkdtemp(prefix="vsl-acceptance-")
    os.makedirs(tmp, exist_ok=True)
    vsl_spp = args.vsl_spp or args.spp
    print(f"{args.vpls} light paths per pass, seed 7, {args.spp} spp per pass ({vsl_spp} for vsl), vsl options '{args.vsl_options}'; relMSE / p99.9 rel. error / mean bias vs Mitsuba 3")
    print(f"{'scene':<15} {'method':<34} {'passes':>6} {'s':>7} {'relMSE':>9} {'p99.9':>8} {'bias':>7}")
    for name in args.scenes.split(","):
        found = locate(name)
        if not found:
            print(f"{name}: scene or reference missing, skipped", file=sys.stderr)
            continue
        scene, ref = found
        w, h = map(int, re.search(r"ref-(\d+)x(\d+)", ref).groups())
        base = os.path.join(tmp, name)
        runs = []
        vsl_extra = ["--integrator", "vsl"] + shlex.split(args.vsl_options)
        t_vsl, _ = render(scene, base + "-vsl.exr", w, h, args.vpls, vsl_extra, vsl_spp)
        label = " ".join(["VSL"] + vsl_extra[2:] + ([f"--spp {vsl_spp}"] if vsl_spp != args.spp else []))
        runs.append(("vsl", label, base + "-vsl.exr", t_vsl, 1))
        diffuse = ["--integrator", "vpl", "--emission", "diffuse", "--clamp", "geometry"]
        full = ["--integrator", "vpl", "--emission", "full", "--clamp", "none"]
        for key, label, extra in [("vpl-diffuse", "VPL diffuse + geometry clamp", diffuse),
                                  ("vpl-full", "VPL full BSDF, unclamped", full)]:
            out = f"{base}-{key}.exr"
            t, p = render(scene, out, w, h, args.vpls, extra, args.spp)
            runs.append((key, label + ", same paths", out, t, p))
            # Passes that fit in T plus half a pass (the one-pass time t just measured): the
            # pass count whose total time is the closest to T.
            out_t = f"{base}-{key}-time.exr"
            t, p = render(scene, out_t, w, h, args.vpls,
                          extra + ["--passes", "100000", "--time-limit", f"{t_vsl + t / 2:.2f}"],
                          args.spp)
            runs.append((key + "-time", label + ", same time", out_t, t, p))
        for key, label, img, t, p in runs:
            rel, p999, bias = metrics(img, ref)
            print(f"{name:<15} {label:<34} {p:>6} {t:>7.1f} {rel:>9.4f} {p999:>8.3f} {100*bias:>+6.1f}%")
        sys.stdout.flush()
        if args.reports:
            os.makedirs(args.reports, exist_ok=True)
            pick = {k: (img, t) for k, _, img, t, _ in runs}
            labelled = [(pick["vpl-diffuse-time"], "VPL diffuse+clamp (same time)"),
                        (pick["vpl-full-time"], "VPL full (same time)"),
                        (pick["vsl"], "VSL")]
            subprocess.run([BIN, "report", "--reference", ref, "-o",
                            os.path.join(args.reports, f"{name}.html"),
                            "--title", f"{name}: instant radiosity vs virtual spherical lights",
                            "--times", ",".join(f"{l}={t:.1f}" for (_, t), l in labelled)]
                           + [f"{img}:{l}" for (img, _), l in labelled], check=True,
                           stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    main()
