"""Distributed rendering on Ray: the passes of one render (fresh virtual-light sets for ``vpl``
and ``vsl``, batches of the pixel's sample sequence for ``path``) split into Ray tasks.

Pass ``t`` of a render is a deterministic function of the scene, the settings, the seed and
``t``, so tasks that render disjoint sets of passes and return their raw per-pixel sums add up
to the sums of the single-process render: the result equals ``manylight.render`` with the same
options to float rounding, whatever the number of workers. See docs/python.md.

Also a command line, which ``manylight render … --ray [ADDRESS]`` runs::

    python3 -m manylight.distributed SCENE -o OUT.exr [render options] [--address ADDR] [--workers N]
"""

from __future__ import annotations

import argparse
import hashlib
import io
import os
import shutil
import sys
import tarfile
import tempfile
import time as _time
from typing import Any, Dict, List, Optional

import numpy as np

import manylight as ml

__all__ = ["render", "render_sums", "main"]

#: Passes given to each worker of an unbounded (time-limited) render: far more than a budget
#: can use.
_UNBOUNDED_PASSES = 1 << 16


def _digest(path: str) -> str:
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _scene_tar(scene_dir: str) -> bytes:
    """The scene's directory as an uncompressed tar (what workers that cannot see it unpack)."""
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w") as tar:
        tar.add(scene_dir, arcname=".")
    return buf.getvalue()


def _load(scene_path: str, digest: str, tar_ref: list, defines: Dict[str, Any], ship: bool):
    """The scene on a worker: from its path when the worker sees the same file, else from the
    tar in the object store, unpacked to a temporary directory (returned to be removed)."""
    if not ship and os.path.isfile(scene_path) and _digest(scene_path) == digest:
        return ml.load_file(scene_path, **defines), None
    import ray

    data = ray.get(tar_ref[0])
    tmp = tempfile.mkdtemp(prefix="manylight-scene-")
    with tarfile.open(fileobj=io.BytesIO(data), mode="r") as tar:
        if sys.version_info >= (3, 12):
            tar.extractall(tmp, filter="data")
        else:
            tar.extractall(tmp)  # our own archive, made by the driver
    local = os.path.join(tmp, os.path.basename(scene_path))
    return ml.load_file(local, **defines), tmp


def _task(scene_path, digest, tar_ref, defines, ship, passes, options, fail_marker=None):
    """One Ray task: render passes ``passes`` and return their sums."""
    if fail_marker is not None and not os.path.exists(fail_marker):
        # Tests: the worker dies on the task's first attempt; Ray retries it.
        with open(fail_marker, "w") as f:
            f.write("killed once\n")
        os._exit(1)
    scene, tmp = _load(scene_path, digest, tar_ref, defines, ship)
    try:
        return ml.render_sums(scene, passes, **options)
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)


class _Progress:
    """Finished passes: tqdm if installed, else one line on stderr."""

    def __init__(self, total: Optional[int], show: bool):
        self.total, self.show, self.done, self.bar = total, show, 0, None
        if show:
            try:
                from tqdm import tqdm

                self.bar = tqdm(total=total, unit="pass", desc="passes")
            except ImportError:
                self.bar = None
                self._line()

    def _line(self):
        of = f"/{self.total}" if self.total is not None else ""
        sys.stderr.write(f"\rpasses {self.done}{of}")
        sys.stderr.flush()

    def update(self, n: int):
        self.done += n
        if not self.show:
            return
        if self.bar is not None:
            self.bar.update(n)
        else:
            self._line()

    def close(self):
        if not self.show:
            return
        if self.bar is not None:
            self.bar.close()
        else:
            sys.stderr.write("\n")


def _chunks(passes: List[int], n: int) -> List[List[int]]:
    """``passes`` cut into ``n`` contiguous, nearly equal chunks, in order."""
    n = max(1, min(n, len(passes)))
    q, r = divmod(len(passes), n)
    out, i = [], 0
    for k in range(n):
        size = q + (1 if k < r else 0)
        out.append(passes[i:i + size])
        i += size
    return out


def render_sums(
    scene_path: "os.PathLike[str] | str",
    workers: Optional[int] = None,
    address: Optional[str] = None,
    defines: Optional[Dict[str, Any]] = None,
    progress: bool = False,
    tasks: Optional[int] = None,
    ship: Optional[bool] = None,
    max_retries: int = 3,
    _fail_marker: Optional[str] = None,
    **options: Any,
) -> dict:
    """Like :func:`render`, but returns the added sums: a dict with ``sum``, ``sum_sq`` (float64
    (H, W, 3)), ``count``, ``passes`` (done, sorted), ``spp`` and ``seconds``."""
    import ray

    scene_path = os.path.abspath(os.fspath(scene_path))
    defines = dict(defines or {})
    # Every argument checked here, with the CLI's messages, before any worker starts.
    local = ml.load_file(scene_path, **defines)
    plan = ml.plan(local, **options)
    if not ray.is_initialized():
        if address is not None:
            ray.init(address=address, include_dashboard=False)
        else:
            ray.init(num_cpus=workers or os.cpu_count(), include_dashboard=False)
    if workers is None:
        workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
    timed = options.get("time") is not None
    if timed:
        # Every worker gets the budget: one task per worker, passes dealt round-robin.
        total = plan["passes"] if plan["passes"] is not None else _UNBOUNDED_PASSES * workers
        chunks = [list(range(k + 1, total + 1, workers)) for k in range(workers)]
        chunks = [c for c in chunks if c]
    else:
        all_passes = list(range(1, plan["passes"] + 1))
        chunks = _chunks(all_passes, tasks or 2 * workers)
    digest = _digest(scene_path)
    tar_ref = [ray.put(_scene_tar(os.path.dirname(scene_path)))]
    remote = ray.remote(num_cpus=1, max_retries=max_retries)(_task)
    start = _time.perf_counter()
    refs = [
        remote.remote(scene_path, digest, tar_ref, defines, bool(ship), c, options,
                      _fail_marker if k == 0 else None)
        for k, c in enumerate(chunks)
    ]
    index = {r: k for k, r in enumerate(refs)}
    results: List[Optional[dict]] = [None] * len(refs)
    bar = _Progress(plan["passes"], progress)
    try:
        pending = list(refs)
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for r in ready:
                res = ray.get(r)
                results[index[r]] = res
                bar.update(len(res["passes"]))
    except KeyboardInterrupt:
        for r in refs:
            ray.cancel(r, force=True)
        raise
    finally:
        bar.close()
    seconds = _time.perf_counter() - start
    # Added in pass order (the chunks are in order), whatever order they finished in.
    total_sum = np.zeros_like(results[0]["sum"])
    total_sq = np.zeros_like(results[0]["sum_sq"])
    count, spp, done = 0, 0, []
    for res in results:
        total_sum += res["sum"]
        total_sq += res["sum_sq"]
        count += res["count"]
        spp += res["spp"]
        done.extend(res["passes"])
    return {"sum": total_sum, "sum_sq": total_sq, "count": count, "passes": sorted(done),
            "spp": spp, "seconds": seconds}


def render(
    scene_path: "os.PathLike[str] | str",
    workers: Optional[int] = None,
    address: Optional[str] = None,
    **render_options: Any,
) -> np.ndarray:
    """Renders the scene file ``scene_path`` on Ray and returns the image as float32 (H, W, 3).

    ``render_options`` are those of :func:`manylight.render` (``integrator``, ``spp``,
    ``passes``, ``seed``, ``width``, ``height``, ``time``, ``max_depth`` and the integrator
    keywords), plus ``defines`` (a dict of ``-D`` values), ``progress`` (a bar of finished
    passes), ``tasks`` (how many tasks the passes are cut into; default twice the workers) and
    ``ship`` (True: workers always load the scene from the copy in the object store).

    ``address`` is a Ray cluster's (``ray.init(address=...)``); without it a local cluster of
    ``workers`` CPUs is started (unless Ray is already initialised). With ``time``, every
    worker renders its share of the passes for that long.
    """
    out = render_sums(scene_path, workers=workers, address=address, **render_options)
    if out["count"] == 0:
        raise ml.Error("no pass was completed")
    return (out["sum"] / out["count"]).astype(np.float32)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m manylight.distributed",
        description="Render a scene on a Ray cluster (what `manylight render --ray` runs).")
    p.add_argument("scene")
    p.add_argument("-o", "--output")
    p.add_argument("--integrator")
    p.add_argument("--spp", type=int)
    p.add_argument("--passes")
    p.add_argument("--time", "--time-limit", type=float)
    p.add_argument("--width", type=int)
    p.add_argument("--height", type=int)
    p.add_argument("-D", dest="define", action="append", default=[])
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-depth", type=int)
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--address", help="Ray cluster address (default: a local cluster)")
    p.add_argument("--workers", type=int, help="CPUs of the local cluster (default: all)")
    p.add_argument("--tasks", type=int, help="tasks to cut the passes into")
    for name in ml.OPTIONS:
        flag = "--" + name.replace("_", "-")
        if name in ml._SWITCHES:
            p.add_argument(flag, action="store_true", default=None)
        else:
            p.add_argument(flag)
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)
    defines = {}
    for d in args.define:
        name, sep, value = d.partition("=")
        if not sep or not name:
            print(f"error: expected name=value, got '{d}'", file=sys.stderr)
            return 1
        defines[name] = value
    output = args.output or os.path.splitext(os.path.basename(args.scene))[0] + ".exr"
    options = {name: getattr(args, name) for name in ml.OPTIONS
               if getattr(args, name) is not None}
    try:
        out = render_sums(
            args.scene, workers=args.workers, address=args.address, defines=defines,
            progress=not args.quiet, tasks=args.tasks, integrator=args.integrator,
            spp=args.spp, passes=args.passes, time=args.time, width=args.width,
            height=args.height, seed=args.seed, max_depth=args.max_depth, **options)
        if out["count"] == 0:
            raise ml.Error("no pass was completed; nothing written")
        ml.write_image(output, (out["sum"] / out["count"]).astype(np.float32))
    except ml.Error as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("\ninterrupted: nothing written", file=sys.stderr)
        return 130
    print(f"{output}: {len(out['passes'])} passes, {out['spp']} spp in {out['seconds']:.2f} s "
          f"on Ray")
    return 0


if __name__ == "__main__":
    sys.exit(main())
