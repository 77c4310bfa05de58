"""render gives the CLI's EXR as numpy arrays, cancels on Ctrl-C, and adds little time."""

import _thread
import threading
import time

import numpy as np
import pytest
import shadetree

SCENE = "examples/vase/scene.toml"
SMALL = dict(width=64, height=48, spp=4)


def test_render_equals_the_clis_exr(cli, tmp_path):
    exr = tmp_path / "vase.exr"
    cli("render", SCENE, "--width", 64, "--height", 48, "--spp", 4, "--aov", "depth,normal",
        "--exr", exr, "-o", tmp_path / "vase.png", "--quiet", check=True)
    want = shadetree.read_exr(exr, allow_paths=[tmp_path])
    got = shadetree.render(SCENE, aovs=["depth", "normal"], **SMALL)
    assert sorted(got) == sorted(want)
    assert got["Ci"].shape == (48, 64, 4) and got["Ci"].dtype == np.float32
    assert got["depth"].shape == (48, 64)
    assert got["normal"].shape == (48, 64, 3)
    for name in want:
        # Within 1e-6 as the issue asks; in fact bit for bit (depth is infinite where no
        # surface is: equal there too), so the same bytes once encoded.
        np.testing.assert_allclose(got[name], want[name], rtol=0, atol=1e-6, err_msg=name)
        np.testing.assert_array_equal(got[name], want[name], err_msg=name)
    # The background is opaque and the vase is not the table: a picture, not a blank.
    assert got["Ci"][..., 3].min() == 1.0
    assert got["Ci"][..., :3].std() > 0.05


def test_render_of_a_gltf_with_a_graph(cli, tmp_path):
    glb = tmp_path / "flower.glb"
    cli("gen", "flower", "-o", glb, check=True)
    arrays = shadetree.render(glb, graph="graphs/toon.shade", width=32, height=24, spp=1)
    assert arrays["Ci"].shape == (24, 32, 4)
    assert arrays["Ci"][..., 3].max() == 1.0


def test_render_set_overrides_the_graph(cli, tmp_path):
    exr = tmp_path / "o.exr"
    cli("render", SCENE, "--graph", "graphs/toon.shade", "--set", "threshold=0.8", "--width", 32,
        "--height", 24, "--spp", 1, "--exr", exr, "-o", tmp_path / "o.png", "--quiet", check=True)
    got = shadetree.render(SCENE, graph="graphs/toon.shade", set={"threshold": 0.8}, width=32, height=24, spp=1)
    want = shadetree.read_exr(exr, allow_paths=[tmp_path])
    np.testing.assert_allclose(got["Ci"], want["Ci"], rtol=0, atol=1e-6)


def test_ctrl_c_cancels_a_render():
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # Minutes of work in a debug build: only a cancel ends it in time.
        shadetree.render(SCENE, width=1280, height=960, spp=256)
    assert time.monotonic() - start < 10


def test_a_progress_callback_sees_tiles_and_can_cancel():
    seen = []

    def progress(done, total):
        seen.append((done, total))
        return done > 0

    with pytest.raises(shadetree.RenderError, match="cancelled"):
        shadetree.render(SCENE, width=640, height=480, spp=64, progress=progress)
    assert seen[-1][0] > 0 and seen[-1][1] >= seen[-1][0]


def test_the_binding_adds_under_ten_percent_over_the_librarys_time():
    shadetree.render(SCENE, **SMALL)
    wall = library = 0.0
    for _ in range(100):
        start = time.perf_counter()
        shadetree.render(SCENE, **SMALL)
        wall += time.perf_counter() - start
        library += shadetree._native.last_render_seconds()
    overhead = (wall - library) / library
    print(f"100 renders: {wall:.3f} s in Python, {library:.3f} s in the library ({overhead:+.1%})")
    assert overhead <= 0.10
