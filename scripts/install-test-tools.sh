#!/usr/bin/env bash
# Installs the tools that some tests use and otherwise skip: Debian's chromium (the report's
# browser test) and, from PyPI, numpy and NVIDIA's flip-evaluator (the independent metric checks).
set -euo pipefail
if ! command -v chromium >/dev/null 2>&1; then
    apt-get update -qq && apt-get install -y -qq chromium
fi
python3 -c "import numpy, flip_evaluator" 2>/dev/null || python3 -m pip install -q numpy flip-evaluator==1.7
