"""Shared fixtures: the bundled Cornell box and the release CLI built from this tree."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORNELL = ROOT / "scenes" / "cornell-box" / "scene.xml"


@pytest.fixture(scope="session")
def cornell():
    return str(CORNELL)


@pytest.fixture(scope="session")
def cli():
    """The release `manylight` of this tree: $MANYLIGHT_CLI, else built with cargo."""
    path = os.environ.get("MANYLIGHT_CLI")
    if path:
        return path
    subprocess.run(["cargo", "build", "--release", "--locked", "-p", "manylight"], cwd=ROOT,
                   check=True)
    meta = json.loads(subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"], cwd=ROOT, check=True,
        capture_output=True, text=True).stdout)
    return str(pathlib.Path(meta["target_directory"]) / "release" / "manylight")
