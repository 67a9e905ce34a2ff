#!/usr/bin/env python3
"""Independent check of `manylight compare`: MSE and relMSE of a test image against a reference,
computed with numpy in float64 from the files as read by flip-evaluator's own image loader
(tinyexr for .exr, stb_image for .png; pip install flip-evaluator numpy).

    python3 scripts/check_metrics.py TEST.exr REFERENCE.exr       # prints JSON {"mse":…, "relmse":…}

Definitions (as in crates/metrics/src/pixel.rs): means over all pixels and the three channels of
(x - r)^2 and (x - r)^2 / (r^2 + 0.01). PNG inputs are decoded from sRGB to linear first.
"""
import json
import sys

import flip_evaluator
import numpy as np


def load_linear(path):
    img = np.asarray(flip_evaluator.load(path), dtype=np.float64)[..., :3]
    if not path.lower().endswith(".exr"):
        img = np.where(img <= 0.04045, img / 12.92, ((img + 0.055) / 1.055) ** 2.4)
    return img


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    x, r = load_linear(sys.argv[1]), load_linear(sys.argv[2])
    if x.shape != r.shape:
        sys.exit(f"sizes differ: {x.shape} vs {r.shape}")
    d2 = (x - r) ** 2
    print(json.dumps({"mse": float(d2.mean()), "relmse": float((d2 / (r * r + 0.01)).mean())}))


if __name__ == "__main__":
    main()
