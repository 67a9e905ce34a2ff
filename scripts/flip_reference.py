#!/usr/bin/env python3
"""Reference FLIP values for the image pairs in crates/metrics/tests/data/, computed with NVIDIA's
flip-evaluator wheel (pip install flip-evaluator). Writes flip_reference.json beside the images.

Usage: python3 scripts/flip_reference.py [crates/metrics/tests/data]
"""
import json
import sys
from pathlib import Path

import flip_evaluator as flip
import numpy as np

CASES = [
    # name, image prefix, extension, dynamic range, parameters. The wheel (1.7) matches tone
    # mapper names case-sensitively in lower case; "Hable" silently falls back to ACES.
    ("hdr_aces", "hdr", "exr", "HDR", {}),
    ("hdr_hable", "hdr", "exr", "HDR", {"tonemapper": "hable"}),
    ("hdr_reinhard", "hdr", "exr", "HDR", {"tonemapper": "reinhard"}),
    ("hdr_even_aces", "hdr_even", "exr", "HDR", {}),
    ("ldr", "ldr", "png", "LDR", {}),
    ("ldr_ppd40", "ldr", "png", "LDR", {"ppd": 40.0}),
]


def main():
    data = Path(sys.argv[1] if len(sys.argv) > 1 else "crates/metrics/tests/data")
    out = {"flip_evaluator_version": getattr(flip, "__version__", None), "cases": {}}
    try:
        from importlib.metadata import version
        out["flip_evaluator_version"] = version("flip-evaluator")
    except Exception:
        pass
    for name, prefix, ext, dr, params in CASES:
        ref = flip.load(str(data / f"{prefix}_reference.{ext}"))
        test = flip.load(str(data / f"{prefix}_test.{ext}"))
        err, mean, used = flip.evaluate(ref, test, dr, applyMagma=False, parameters=dict(params))
        err = np.asarray(err, dtype=np.float64).reshape(ref.shape[0], ref.shape[1])
        case = {
            "reference": f"{prefix}_reference.{ext}",
            "test": f"{prefix}_test.{ext}",
            "dynamic_range": dr,
            "parameters": params,
            "mean": float(mean),
            "ppd": float(used["ppd"]),
            "map": [round(float(v), 7) for v in err.ravel()],
        }
        if dr == "HDR":
            case.update(
                start_exposure=float(used["startExposure"]),
                stop_exposure=float(used["stopExposure"]),
                num_exposures=int(used["numExposures"]),
                tonemapper=used["tonemapper"],
            )
        out["cases"][name] = case
        print(f"{name}: mean FLIP {mean:.6f}")
    (data / "flip_reference.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
