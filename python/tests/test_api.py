"""manylight.render and friends against the CLI."""

import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import manylight as ml


def cli_render(cli, scene, out, *args):
    subprocess.run([cli, "render", scene, "-o", str(out), "--quiet", *args], check=True,
                   capture_output=True)
    return ml.read_image(out)


@pytest.mark.parametrize("integrator,args,kwargs", [
    ("path", ["--spp", "8"], dict(spp=8)),
    ("vpl", ["--spp", "2", "--passes", "2", "--vpls", "32", "--clamp", "geometry"],
     dict(spp=2, passes=2, vpls=32, clamp="geometry")),
    ("vsl", ["--passes", "2", "--vpls", "16", "--radius", "global", "--radius-fraction", "0.1",
             "--progressive"],
     dict(passes=2, vpls=16, radius="global", radius_fraction=0.1, progressive=True)),
    ("mis", ["--spp", "4", "--passes", "4", "--connections", "2", "--light-paths", "0.5"],
     dict(spp=4, passes=4, connections=2, light_paths=0.5)),
    # The pilot chooses the mix; without a time budget its cost is counted in rays, so the
    # choice, and the image, are the same in both.
    ("mis", ["--spp", "2", "--passes", "2"], dict(spp=2, passes=2)),
])
def test_render_equals_the_cli_exr_bit_for_bit(cli, cornell, tmp_path, integrator, args, kwargs):
    out = tmp_path / "cli.exr"
    expected = cli_render(cli, cornell, out, "-D", f"integrator={integrator}", "--width", "32",
                          "--height", "32", "--seed", "3", *args)
    scene = ml.load_file(cornell, integrator=integrator)
    image = ml.render(scene, width=32, height=32, seed=3, **kwargs)
    assert image.dtype == np.float32 and image.shape == (32, 32, 3)
    assert image.tobytes() == expected.tobytes()
    assert image.mean() > 0


def test_write_read_compare(cornell, tmp_path):
    image = ml.render(ml.load_file(cornell, integrator="path"), spp=4, width=32, height=32)
    path = tmp_path / "a.exr"
    ml.write_image(path, image)
    back = ml.read_image(path)
    assert back.tobytes() == image.tobytes()
    same = ml.compare(image, back)
    assert same["mse"] == 0.0
    other = ml.render(ml.load_file(cornell, integrator="path"), spp=4, width=32, height=32,
                      seed=1)
    c = ml.compare(path, other)
    assert c["test"] == str(path) and c["mse"] > 0
    assert {"width", "height", "mse", "relmse", "flip", "bias"} <= set(c)


def test_compare_has_the_cli_json_fields(cli, cornell, tmp_path):
    a, b = tmp_path / "a.exr", tmp_path / "b.exr"
    cli_render(cli, cornell, a, "-D", "integrator=path", "--width", "32", "--height", "32",
               "--spp", "2")
    cli_render(cli, cornell, b, "-D", "integrator=path", "--width", "32", "--height", "32",
               "--spp", "2", "--seed", "1")
    import json
    expected = json.loads(subprocess.run([cli, "compare", str(a), str(b), "--json"], check=True,
                                         capture_output=True, text=True).stdout)
    got = ml.compare(str(a), str(b))
    assert set(got) == set(expected)
    for name in ("mse", "relmse", "smape", "flip"):
        assert got[name] == pytest.approx(expected[name], rel=1e-9)


def test_info_is_the_cli_info(cli, cornell):
    expected = subprocess.run([cli, "info", cornell, "-D", "integrator=vpl"], check=True,
                              capture_output=True, text=True).stdout
    assert ml.load_file(cornell, integrator="vpl").info() == expected


def test_bad_scene_raises_with_file_and_line(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<scene version="3.0.0">\n  <shape type="sphere">\n'
                   '    <float name="radius" value="abc"/>\n  </shape>\n</scene>\n')
    with pytest.raises(ml.Error) as e:
        ml.load_file(bad)
    assert f"{bad}:3:" in str(e.value)
    assert isinstance(e.value, ValueError)
    broken = tmp_path / "broken.xml"
    broken.write_text('<scene version="3.0.0">\n  <shape type="sphere">\n</scene>\n')
    with pytest.raises(ml.Error, match=f"{broken}:3:"):
        ml.load_file(broken)


def test_bad_parameter_names_its_keyword_like_the_cli_flag(cornell):
    scene = ml.load_file(cornell, integrator="vpl")
    with pytest.raises(ml.Error, match="--vpls"):
        ml.render(scene, width=8, height=8, vpls="many")
    with pytest.raises(ml.Error, match="--radius-fraction"):
        ml.render(scene, width=8, height=8, radius_fraction=0.1)  # a vsl option
    with pytest.raises(ml.Error, match="--time"):
        ml.render(scene, width=8, height=8, time=-1)
    with pytest.raises(ml.Error, match="--spp"):
        ml.render(scene, width=8, height=8, spp=-1)


def test_wrong_keyword_is_a_type_error_naming_the_accepted_ones(cornell):
    scene = ml.load_file(cornell, integrator="path")
    with pytest.raises(TypeError) as e:
        ml.render(scene, spp=1, width=8, height=8, vlps=64)
    message = str(e.value)
    assert "'vlps'" in message
    for name in ("vpls", "radius_fraction", "gather", "progressive", "spp", "max_depth"):
        assert name in message


def test_ctrl_c_interrupts_a_render(cornell):
    # Python raises KeyboardInterrupt on SIGINT only if it started with SIGINT's default
    # disposition; a shell's background job (`cmd &`) inherits it ignored. Install the handler so
    # the test does not depend on how it was started.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        scene = ml.load_file(cornell, integrator="path")
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            ml.render(scene, spp=1 << 20, width=64, height=64)
        assert time.perf_counter() - start < 10
    finally:
        signal.signal(signal.SIGINT, previous)


def test_render_sums_of_disjoint_passes_add_up(cornell):
    scene = ml.load_file(cornell, integrator="vpl")
    opts = dict(width=16, height=16, passes=4, vpls=16)
    whole = ml.render(scene, **opts)
    a = ml.render_sums(scene, [1, 2], **opts)
    b = ml.render_sums(scene, [3, 4], **opts)
    mean = ((a["sum"] + b["sum"]) / (a["count"] + b["count"])).astype(np.float32)
    np.testing.assert_allclose(mean, whole, rtol=1e-5, atol=1e-7)
    with pytest.raises(ml.Error, match="pass 5"):
        ml.render_sums(scene, [5], **opts)
