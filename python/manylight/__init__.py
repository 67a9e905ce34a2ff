"""manylight from Python: load Mitsuba scenes, render them to numpy arrays, compare images.

Every render goes through the same Rust code as ``manylight render``, so the same settings and
seed give exactly the CLI's image. See docs/python.md.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _native
from ._native import Error, Scene

__all__ = [
    "Error",
    "Scene",
    "load_file",
    "render",
    "render_sums",
    "write_image",
    "read_image",
    "compare",
    "OPTIONS",
    "INTEGRATORS",
]

#: The integrator options ``render`` takes as keywords (the CLI's flags with underscores).
OPTIONS = tuple(name for name, _ in _native.integrator_options())
_SWITCHES = frozenset(name for name, switch in _native.integrator_options() if switch)
#: The integrators, name -> description.
INTEGRATORS = dict(_native.integrators())

_RENDER_ARGS = ("integrator", "spp", "seed", "width", "height", "time", "passes", "max_depth")

PathLike = Union[str, "os.PathLike[str]"]


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def load_file(path: PathLike, **defines: Any) -> Scene:
    """Loads a Mitsuba XML scene; keywords are ``-D name=value`` defines."""
    return _native.load_file(os.fspath(path), [(k, _text(v)) for k, v in defines.items()])


def _scene(scene: Union[Scene, PathLike]) -> Scene:
    return scene if isinstance(scene, Scene) else load_file(scene)


def _options(function: str, options: Dict[str, Any]) -> list:
    """The integrator keywords as (property, text) pairs; a wrong keyword is a TypeError."""
    unknown = sorted(k for k in options if k not in OPTIONS)
    if unknown:
        accepted = ", ".join(("scene",) + _RENDER_ARGS + ("progress",) + OPTIONS)
        raise TypeError(
            f"{function}() got an unexpected keyword argument '{unknown[0]}' "
            f"(accepted: {accepted})"
        )
    pairs = []
    for name, value in options.items():
        if value is None or (name in _SWITCHES and value is False):
            continue
        pairs.append((name, _text(value)))
    return pairs


def _count(name: str, value: Any, low: int = 0, high: int = 2**32 - 1) -> Optional[int]:
    """An integer option, refused as the CLI refuses a bad ``--name`` value."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not (
            low <= value <= high):
        raise Error(f"invalid value '{value}' for --{name.replace('_', '-')}: "
                    f"expected an integer from {low} to {high}")
    return int(value)


def _native_args(integrator, spp, seed, width, height, time, passes, max_depth, options, function):
    spp, width, height = _count("spp", spp), _count("width", width), _count("height", height)
    seed = _count("seed", seed, high=2**64 - 1)
    max_depth = _count("max_depth", max_depth, low=-2**31, high=2**31 - 1)
    return dict(
        integrator=integrator,
        spp=spp,
        seed=seed,
        width=width,
        height=height,
        time=None if time is None else float(time),
        passes=None if passes is None else _text(passes),
        max_depth=max_depth,
        options=_options(function, options),
    )


def _array(data: bytes, width: int, height: int) -> np.ndarray:
    return np.frombuffer(data, dtype="<f4").reshape(height, width, 3).astype(np.float32)


def render(
    scene: Union[Scene, PathLike],
    integrator: Optional[str] = None,
    spp: Optional[int] = None,
    seed: int = 0,
    width: Optional[int] = None,
    height: Optional[int] = None,
    time: Optional[float] = None,
    passes: Optional[int] = None,
    progress: bool = False,
    max_depth: Optional[int] = None,
    **options: Any,
) -> np.ndarray:
    """Renders ``scene`` (a Scene or a path) as ``manylight render`` does; returns a linear
    float32 array of shape (height, width, 3).

    The keywords are the CLI's options with underscores (``vpls=64``, ``radius_fraction=0.1``,
    ``progressive=True``). Scene and parameter errors raise :class:`manylight.Error` with the
    CLI's located message; Ctrl-C stops the render and raises ``KeyboardInterrupt``.
    """
    args = _native_args(integrator, spp, seed, width, height, time, passes, max_depth, options,
                        "render")
    data, w, h, _info = _native.render(_scene(scene), args, bool(progress))
    return _array(data, w, h)


def plan(scene: Union[Scene, PathLike], integrator=None, spp=None, seed=0, width=None,
         height=None, time=None, passes=None, max_depth=None, **options: Any) -> dict:
    """What ``render`` with these arguments would do, without rendering: a dict with
    ``integrator``, ``passes`` (None: until ``time`` is spent), ``pass_spp``, ``width``,
    ``height``. Raises like ``render`` on a bad argument."""
    args = _native_args(integrator, spp, seed, width, height, time, passes, max_depth, options,
                        "plan")
    return _native.plan_render(_scene(scene), args)


def render_sums(scene: Union[Scene, PathLike], pass_indices, integrator=None, spp=None, seed=0,
                width=None, height=None, time=None, passes=None, max_depth=None,
                **options: Any) -> dict:
    """Renders only passes ``pass_indices`` (1-based indices of the render these arguments
    describe) and returns their raw sums: a dict with ``sum`` and ``sum_sq`` (float64 arrays
    (height, width, 3)), ``count`` (units per pixel), ``passes`` (those done, in order) and
    ``spp``. Sums of disjoint sets of passes add up to the sums of the whole render; the image
    is ``sum / count``. With ``time``, passes start only while they fit in the budget."""
    args = _native_args(integrator, spp, seed, width, height, time, passes, max_depth, options,
                        "render_sums")
    s, s2, count, w, h, done, spp_done = _native.render_sums(
        _scene(scene), [int(t) for t in pass_indices], args)
    shape = (h, w, 3)
    return {
        "sum": np.frombuffer(s, dtype="<f8").reshape(shape).copy(),
        "sum_sq": np.frombuffer(s2, dtype="<f8").reshape(shape).copy(),
        "count": count,
        "passes": list(done),
        "spp": spp_done,
    }


def _rgb(array: np.ndarray) -> np.ndarray:
    a = np.asarray(array, dtype=np.float32)
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] not in (3, 4):
        raise ValueError(f"expected an image of shape (H, W, 3), got {a.shape}")
    return np.ascontiguousarray(a[:, :, :3], dtype="<f4")


def write_image(path: PathLike, array: np.ndarray) -> None:
    """Writes a (H, W, 3) image: .exr linear float RGB, .png sRGB 8-bit."""
    a = _rgb(array)
    _native.write_image(os.fspath(path), a.tobytes(), a.shape[1], a.shape[0])


def read_image(path: PathLike) -> np.ndarray:
    """Reads an image (.exr, .png, .jpg, .hdr) as linear float32 (H, W, 3)."""
    data, w, h = _native.read_image(os.fspath(path))
    return _array(data, w, h)


def _is_ldr(path: Any) -> bool:
    return isinstance(path, (str, os.PathLike)) and os.fspath(path).lower().endswith(
        (".png", ".jpg", ".jpeg"))


def compare(image: Union[np.ndarray, PathLike], reference: Union[np.ndarray, PathLike]) -> dict:
    """Every metric of ``image`` against ``reference`` (arrays or image paths): the fields of
    ``manylight compare --json`` (``test`` and ``reference`` when given as paths)."""
    ldr = _is_ldr(image) and _is_ldr(reference)
    a = _rgb(read_image(image) if not isinstance(image, np.ndarray) else image)
    r = _rgb(read_image(reference) if not isinstance(reference, np.ndarray) else reference)
    if a.shape != r.shape:
        raise Error(f"image is {a.shape[1]}×{a.shape[0]}, reference {r.shape[1]}×{r.shape[0]}")
    out = json.loads(_native.compare(a.tobytes(), r.tobytes(), a.shape[1], a.shape[0], ldr))
    if not isinstance(image, np.ndarray):
        out["test"] = os.fspath(image)
    if not isinstance(reference, np.ndarray):
        out["reference"] = os.fspath(reference)
    return out
