#!/usr/bin/env bash
# The whole test suite: the Rust workspace, then the Python package's tests (python/tests) in a
# virtual environment with the package installed from this tree (pip install ./python).
#
#   scripts/test.sh            # venv in .venv-test (or $MANYLIGHT_VENV)
#
# The Python tests compare with the release CLI of this tree, which is built here.
set -euo pipefail
cd "$(dirname "$0")/.."

cargo test --workspace --locked

cargo build --release --locked -p manylight
target_dir=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')

venv=${MANYLIGHT_VENV:-.venv-test}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet ./python numpy ray pytest
MANYLIGHT_CLI="$target_dir/release/manylight" "$venv/bin/python" -m pytest -q python/tests
