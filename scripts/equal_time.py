#!/usr/bin/env python3
"""Equal-time comparison of path, mis, vsl and clamped VPLs on every scene (docs/results/mis.md).

    cargo build --release -p manylight
    python3 scripts/equal_time.py --time 30 --out /tmp/eq30 [--scenes cornell-box,...]
        [--methods path,mis,...] [--keep]

For each scene of scenes/ and ../shared/scenes (one copy of each name, the bundled one first),
runs `manylight experiment SCENE --reference REF --time T --methods ... --images DIR` with the
film at the reference's size, then writes OUT/table.md (seconds, passes and relMSE of every
method, recomputed from its image at full precision, and the ratio to path's; the reference's
own expected relMSE, which every measured one includes; mis's choice and strategy shares) and
OUT/SCENE.png (reference, then each method's image,
labelled, via scripts/side_by_side.py). With --keep, scenes whose experiment output already
exists in OUT are not rendered again. Run nothing else beside it: every method gets the same
wall-clock seconds.
"""
import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# The methods, as experiment's --methods names them, and their labels in the strips.
LABELS = {"path": "PATH", "mis": "MIS", "vsl": "VSL", "vpl:emission=diffuse,clamp=geometry": "VPL CLAMPED"}
METHODS = ",".join(LABELS)


def image_name(method):
    """The file experiment --images writes for a method (non-alphanumerics become '_')."""
    return "".join(c if c.isalnum() else "_" for c in method) + ".exr"


def scenes(shared):
    """(name, scene.xml, reference.exr) of every scene with a Mitsuba reference."""
    found = {}
    for folder, refs in [(ROOT / "scenes", None), (shared / "scenes", shared / "references")]:
        if not folder.is_dir():
            continue
        for d in sorted(folder.iterdir()):
            ref_dir = d / "reference" if refs is None else refs / d.name
            xml = d / "scene.xml"
            if d.name in found or not xml.is_file() or not ref_dir.is_dir():
                continue
            means = sorted(p for p in ref_dir.glob("ref-*.exr") if not p.name.endswith(".var.exr"))
            if means:
                found[d.name] = (xml, means[0])
    return found


def run(cli, name, xml, ref, seconds, out, keep, methods):
    text = out / f"{name}.txt"
    if keep and text.is_file():
        return text.read_text()
    images = out / name
    images.mkdir(parents=True, exist_ok=True)
    cmd = [cli, "experiment", str(xml), "--reference", str(ref), "--time", str(seconds),
           "--methods", methods, "-D", "integrator=path", "--images", str(images),
           "-o", str(out / f"{name}.html")]
    print(" ".join(cmd), flush=True)
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{name}: experiment failed:\n{done.stderr}")
    text.write_text(done.stderr + done.stdout)
    return done.stderr + done.stdout


def relmse(cli, image, ref):
    """relMSE of an image against the reference, at full precision (`manylight compare`)."""
    done = subprocess.run([cli, "compare", str(image), str(ref), "--metric", "relmse"],
                          capture_output=True, text=True, check=True)
    return float(done.stdout.split()[-1])


def reference_floor(ref):
    """The reference's own expected relMSE, mean(var / (ref² + 0.01)) from its variance image:
    what every method's measured relMSE includes besides its own error."""
    import mitsuba as mi
    import numpy as np
    mi.set_variant("scalar_rgb")
    mean = np.array(mi.Bitmap(str(ref)))[:, :, :3].astype(np.float64)
    var = np.array(mi.Bitmap(str(ref).replace(".exr", ".var.exr")))[:, :, :3].astype(np.float64)
    return float((var / (mean * mean + 0.01)).mean())


def parse(report):
    """{method: (seconds, passes, relmse)} from experiment's table (relMSE rounded to 5 places)."""
    rows = {}
    for line in report.splitlines():
        m = re.match(r"^(\S+)\s+([\d.]+)\s+(\d+)\s+([\d.eE+-]+)\s*$", line)
        if m:
            rows[m.group(1)] = (float(m.group(2)), int(m.group(3)), float(m.group(4)))
    return rows


MIS_LINE = re.compile(
    r"^mis: (?P<mix>[^;]+)(?:; pilot (?P<pilot>[\d.]+) s, relative efficiency (?P<eff>[^;]+))?; "
    r"(?P<paths>\d+) light paths \((?P<light_s>[\d.]+) s\), camera paths (?P<camera_s>[\d.]+) s, "
    r"light tracing (?P<lt_s>[\d.]+) s; "
    r"rays: light paths (?P<r_light>\d+)%, camera paths (?P<r_camera>\d+)%, "
    r"next-event (?P<r_nee>\d+)%, connections (?P<r_conn>\d+)%, light tracing (?P<r_lt>\d+)%")


def mis_shares(report):
    """What `mis` chose and each strategy's share, from the line experiment prints for it."""
    for line in report.splitlines():
        m = MIS_LINE.match(line)
        if m:
            return m.groupdict()
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", type=float, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--scenes", help="comma-separated names (default: all)")
    ap.add_argument("--shared", type=Path, default=ROOT.parent / "shared")
    ap.add_argument("--cli", default=str(ROOT / "target/release/manylight"))
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--methods", default=METHODS,
                    help=f"a subset of {METHODS} (in experiment's syntax)")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    found = scenes(args.shared)
    names = args.scenes.split(",") if args.scenes else list(found)
    lines = ["| scene | reference's own relMSE | method | seconds | passes | relMSE | ÷ path |",
             "|---|---|---|---|---|---|---|"]
    shares = ["| scene | mix chosen | pilot s | light paths s | camera paths s | light tracing s | rays: light paths, camera paths, next-event, connections, light tracing |",
              "|---|---|---|---|---|---|---|"]
    for name in names:
        xml, ref = found[name]
        report = run(args.cli, name, xml, ref, args.time, args.out, args.keep, args.methods)
        rows = parse(report)
        for method, (secs, passes, _) in list(rows.items()):
            exr = args.out / name / image_name(method)
            if exr.is_file():
                rows[method] = (secs, passes, relmse(args.cli, exr, ref))
        m = mis_shares(report)
        if m:
            shares.append(f"| {name} | {m['mix']} | {m['pilot'] or '–'} | {m['light_s']} | {m['camera_s']} | "
                          f"{m['lt_s']} | {m['r_light']}%, {m['r_camera']}%, {m['r_nee']}%, {m['r_conn']}%, "
                          f"{m['r_lt']}% |")
        path_err = rows.get("path", (0, 0, float("nan")))[2]
        floor = reference_floor(ref)
        best = min(r[2] for r in rows.values())
        for i, method in enumerate(LABELS):
            if method not in rows:
                continue
            s, p, e = rows[method]
            cell = f"**{e:.3g}**" if e == best else f"{e:.3g}"
            first = i == 0
            lines.append(f"| {name if first else ''} | {f'{floor:.2g}' if first else ''} | {method} | "
                         f"{s:.1f} | {p} | {cell} | {e / path_err:.2f} |")
        panels = [f"{ref}:REFERENCE"]
        for method, label in LABELS.items():
            exr = args.out / name / image_name(method)
            if exr.is_file() and method in rows:
                panels.append(f"{exr}:{label} {rows[method][2]:.2E}")
        subprocess.run([sys.executable, str(ROOT / "scripts/side_by_side.py"),
                        str(args.out / f"{name}.png"), *panels], check=True)
    table = "\n".join(lines) + "\n\n" + "\n".join(shares) + "\n"
    (args.out / "table.md").write_text(table)
    print(table)


if __name__ == "__main__":
    main()
