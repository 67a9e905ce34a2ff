"""Writes the uniform-colour EXR files that check `exr_layout::max_expansion` against the
reference OpenEXR library (the most compressible content each method can get). Run from this
folder with `pip install openexr==3.5.3`; the files are committed, so tests need no Python.

Each file is an RGB scan-line image of the value 0.5 named `<method>-<half|float>-<W>x<H>.exr`.
"""
import numpy as np
import OpenEXR

FILES = [
    # method, sample type, width, height: wide layers, where per-chunk overhead matters least
    ("ZIP", np.float16, 4096, 256),
    ("PIZ", np.float16, 4096, 256),
    ("PXR24", np.float32, 4096, 256),
    ("DWAA", np.float16, 16384, 64),
    ("DWAA", np.float32, 16384, 64),
    ("DWAB", np.float16, 4096, 256),
    ("DWAB", np.float32, 4096, 256),
    ("HTJ2K256", np.float16, 256, 256),
]

for method, dtype, w, h in FILES:
    pixels = np.full((h, w, 3), 0.5, dtype=dtype)
    header = {
        "compression": getattr(OpenEXR, method + "_COMPRESSION"),
        "type": OpenEXR.scanlineimage,
    }
    kind = "half" if dtype == np.float16 else "float"
    with OpenEXR.File(header, {"RGB": pixels}) as f:
        f.write(f"{method.lower()}-{kind}-{w}x{h}.exr")
