"""manylight.distributed on a local Ray cluster (two workers) against the single process."""

import numpy as np
import pytest

import manylight as ml

ray = pytest.importorskip("ray")
from manylight import distributed  # noqa: E402


@pytest.fixture(scope="module")
def cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


@pytest.mark.parametrize("integrator,opts", [
    ("path", dict(spp=32, passes=8)),
    ("vpl", dict(passes=6, vpls=32)),
])
def test_two_workers_equal_the_single_process(cluster, cornell, integrator, opts):
    opts = dict(width=32, height=32, seed=5, **opts)
    expected = ml.render(ml.load_file(cornell, integrator=integrator), **opts)
    got = distributed.render(cornell, workers=2, defines={"integrator": integrator}, **opts)
    assert got.dtype == np.float32 and got.shape == expected.shape
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-7)


def test_workers_that_cannot_see_the_scene_get_it_from_the_object_store(cluster, cornell):
    opts = dict(width=16, height=16, spp=8, passes=4)
    expected = ml.render(ml.load_file(cornell, integrator="path"), **opts)
    got = distributed.render(cornell, workers=2, defines={"integrator": "path"}, ship=True,
                             **opts)
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-7)


def test_a_killed_worker_is_retried_and_the_result_is_unchanged(cluster, cornell, tmp_path):
    marker = tmp_path / "killed"
    opts = dict(width=16, height=16, passes=4, vpls=16)
    expected = ml.render(ml.load_file(cornell, integrator="vpl"), **opts)
    out = distributed.render_sums(cornell, workers=2, defines={"integrator": "vpl"},
                                  _fail_marker=str(marker), **opts)
    assert marker.exists(), "the first attempt did not run"
    assert out["passes"] == [1, 2, 3, 4]
    np.testing.assert_allclose((out["sum"] / out["count"]).astype(np.float32), expected,
                               rtol=1e-5, atol=1e-7)


def test_time_gives_every_worker_the_budget(cluster, cornell):
    out = distributed.render_sums(cornell, workers=2, defines={"integrator": "path"},
                                  width=16, height=16, time=1.0)
    assert out["count"] > 0 and len(out["passes"]) >= 2
    assert len(set(out["passes"])) == len(out["passes"])


def test_errors_are_raised_before_any_task(cluster, cornell):
    with pytest.raises(ml.Error, match="--vpls"):
        distributed.render(cornell, workers=2, defines={"integrator": "vpl"}, vpls="x")
