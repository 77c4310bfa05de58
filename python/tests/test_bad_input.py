"""Bad input from Python: wrong types, NaN, huge sizes and paths outside the allowed folders
raise exceptions with the CLI's messages; a Rust panic arrives as an exception."""

import math

import pytest
import shadetree

SCENE = "examples/vase/scene.toml"


def cli_error(p) -> str:
    lines = [l for l in p.stderr.splitlines() if l.startswith("error: ")]
    assert lines, p.stderr
    return lines[-1][len("error: "):]


@pytest.mark.parametrize(
    "call",
    [
        lambda: shadetree.render(42),
        lambda: shadetree.render(SCENE, width="640"),
        lambda: shadetree.render(SCENE, width=64.5),
        lambda: shadetree.render(SCENE, aovs=[1]),
        lambda: shadetree.render(SCENE, set={"x": object()}),
        lambda: shadetree.render(SCENE, set=["threshold=2"]),
        lambda: shadetree.eval("graphs/toon.shade", given={"uv": ("a", 1)}),
        lambda: shadetree.check(3.5),
        lambda: shadetree.render(SCENE, time="now"),
    ],
)
def test_wrong_types_are_type_errors(call):
    with pytest.raises(TypeError):
        call()


def test_nan_time_is_the_clis_error(cli):
    p = cli("render", SCENE, "--time", "NaN", "-o", "/tmp/never.png")
    with pytest.raises(shadetree.ShadetreeError) as e:
        shadetree.render(SCENE, time=math.nan, width=8, height=8)
    assert str(e.value) == cli_error(p)


def test_nan_parameter_is_the_clis_error(cli):
    p = cli("eval", "graphs/toon.shade", "--set", "threshold=nan")
    with pytest.raises(shadetree.InputError) as e:
        shadetree.eval("graphs/toon.shade", set={"threshold": math.nan})
    assert str(e.value) == cli_error(p)


def test_a_huge_frame_is_over_the_budget_as_on_the_cli(cli):
    p = cli("render", SCENE, "--width", 100000, "--height", 100000, "-o", "/tmp/never.png")
    assert p.returncode == 2
    with pytest.raises(shadetree.BudgetError) as e:
        shadetree.render(SCENE, width=100000, height=100000)
    assert str(e.value) == cli_error(p)


def test_no_limits_lifts_the_budget():
    with pytest.raises(shadetree.BudgetError):
        shadetree.render(SCENE, width=4, height=4, spp=5000)
    # Over the sample budget, allowed: a 4 x 4 frame renders.
    arrays = shadetree.render(SCENE, width=4, height=4, spp=5000, no_limits=True)
    assert arrays["Ci"].shape == (4, 4, 4)


def test_a_file_outside_the_allowed_folders_is_refused(cli, tmp_path, repo):
    outside = tmp_path / "elsewhere"
    inside = tmp_path / "project"
    outside.mkdir()
    inside.mkdir()
    (outside / "look.shade").write_text((repo / "graphs" / "toon.shade").read_text())
    preset = inside / "preset.toml"
    preset.write_text(f'graph = "{outside / "look.shade"}"\n')
    p = cli("eval", preset)
    assert p.returncode != 0
    with pytest.raises(shadetree.InputError) as e:
        shadetree.eval(preset)
    assert str(e.value) == p.stderr.strip().removeprefix("error: ")
    assert "outside" in str(e.value) or "allow" in str(e.value)
    assert shadetree.eval(preset, allow_paths=[outside]) == shadetree.eval("graphs/toon.shade")


def test_a_missing_scene_is_an_input_error(cli):
    p = cli("render", "no/such.glb", "-o", "/tmp/never.png")
    with pytest.raises(shadetree.InputError) as e:
        shadetree.render("no/such.glb")
    assert str(e.value) == cli_error(p)


def test_unknown_aov_is_the_clis_usage_error(cli):
    with pytest.raises(shadetree.UsageError) as e:
        shadetree.render(SCENE, aovs=["deepth"], width=8, height=8)
    assert str(e.value) == "--aov: unknown `deepth`; known: depth, normal, objectid, luminance, shadow, ao"


def test_a_rust_panic_becomes_an_exception():
    with pytest.raises(shadetree.InternalError, match="the test asked for a panic"):
        shadetree._native.panic_for_test()
    # The module still works after it.
    assert shadetree.nodes()
