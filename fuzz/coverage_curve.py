#!/usr/bin/env python3
"""Coverage growth of a fuzzing run, counted by another binary over a base corpus.

    python3 fuzz/coverage_curve.py BINARY BASE_DIR WORK_DIR START_EPOCH STEP_S N

For k = 0..N, replays BASE_DIR plus the files of WORK_DIR last written by START_EPOCH + k·STEP_S
with `BINARY -runs=0` and prints libFuzzer's edge count once they are loaded. Used to measure the
texture halves with the full `texture` binary, whose count is the one that matters (each binary
counts edges its own way). An input libFuzzer later shrank counts from its last rewrite, so late
marks are overstated a little.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

binary, base, work = sys.argv[1:4]
start, step, n = float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6])
written = [(os.stat(os.path.join(work, f)).st_mtime, f) for f in os.listdir(work)]
with tempfile.TemporaryDirectory() as scratch:
    for k in range(n + 1):
        cut = start + k * step
        shown = os.path.join(scratch, str(k))
        os.makedirs(shown)
        for when, f in written:
            if when <= cut:
                try:
                    os.link(os.path.join(work, f), os.path.join(shown, f))
                except OSError:  # another file system
                    shutil.copy(os.path.join(work, f), os.path.join(shown, f))
        log = subprocess.run([binary, "-runs=0", "-rss_limit_mb=2048", base, shown],
                             capture_output=True, text=True).stderr
        edges = re.search(r"INITED cov: (\d+)", log)
        print(f"{k * step / 60:5.0f} min  files {len(os.listdir(shown)):6d}  "
              f"edges {edges.group(1) if edges else '?'}", flush=True)
        shutil.rmtree(shown)
