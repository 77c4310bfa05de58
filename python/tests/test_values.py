"""check, eval, test and nodes give what the CLI prints, as Python values."""

import json
from pathlib import Path

import pytest
import shadetree


def cli_diagnostics(stderr: str) -> str:
    """The CLI's report less its closing `checked N files` line."""
    lines = stderr.splitlines(keepends=True)
    assert lines[-1].startswith("checked "), stderr
    return "".join(lines[:-1])


def test_check_finds_the_clis_diagnostics_on_the_bad_input_corpus(cli, repo):
    files = sorted((repo / "tests" / "bad").glob("*.shade"))
    assert len(files) > 40
    for f in files:
        rel = f.relative_to(repo)
        found = shadetree.check(rel)
        assert found, f"{rel}: nothing found"
        assert shown_as_the_cli(found) == cli_diagnostics(cli("check", rel).stderr), rel


def shown_as_the_cli(found) -> str:
    """The CLI shows the first 50 diagnostics of a file, a blank line between, then a count."""
    text = "\n".join(d["rendered"] for d in found[:50])
    if len(found) > 50:
        more = len(found) - 50
        text += f"\n... and {more} more diagnostic{'s' if more > 1 else ''} (only the first 50 are shown)\n"
    return text


def test_check_gives_each_diagnostic_its_place(repo):
    [d] = shadetree.check("tests/bad/sem_bad_enum.shade")
    assert d == {
        "severity": "error",
        "file": "tests/bad/sem_bad_enum.shade",
        "line": 2,
        "column": 53,
        "code": "E0231",
        "message": "`liner` is not a valid `interpolation` for `ramp`",
        "hint": "did you mean `linear`?",
        "rendered": d["rendered"],
    }


@pytest.mark.parametrize("name", ["preset_bad_value.toml", "preset_unknown_param.toml"])
def test_check_of_a_bad_preset_is_the_clis(cli, name):
    rel = f"tests/fixtures/{name}"
    [d] = shadetree.check(rel)
    assert d["severity"] == "error"
    assert d["rendered"] == cli_diagnostics(cli("check", rel).stderr)


def test_check_of_good_graphs_finds_nothing():
    assert [d for d in shadetree.check("graphs/toon.shade") if d["severity"] == "error"] == []


@pytest.mark.parametrize(
    "graph, given, set_",
    [
        ("graphs/toon.shade", {}, {}),
        ("graphs/toon.shade", {"facing": 0.25, "uv": (0.2, 0.7)}, {}),
        ("graphs/charcoal.shade", {"facing": 0.8}, {}),
    ],
)
def test_eval_equals_eval_json(cli, graph, given, set_):
    args = ["eval", graph, "--json"]
    for k, v in given.items():
        text = f"vec2({v[0]}, {v[1]})" if isinstance(v, tuple) else str(v)
        args += ["--given", f"{k}={text}"]
    want = json.loads(cli(*args, check=True).stdout)
    got = shadetree.eval(graph, given=given, set=set_)
    assert got == {k: tuple(v) if isinstance(v, list) else v for k, v in want.items()}


def test_eval_with_set_equals_the_cli(cli):
    want = json.loads(cli("eval", "graphs/toon.shade", "--json", "--given", "luminance=0.8",
                          "--set", "threshold=0.9", "--set", "shade=rgb(0.1, 0.2, 0.3)").stdout)
    got = shadetree.eval("graphs/toon.shade", given={"luminance": 0.8},
                         set={"threshold": 0.9, "shade": "rgb(0.1, 0.2, 0.3)"})
    assert got == {k: tuple(v) if isinstance(v, list) else v for k, v in want.items()}
    assert got["Ci"] == pytest.approx((0.1, 0.2, 0.3))


def test_eval_errors_carry_the_clis_message(cli):
    p = cli("eval", "graphs/toon.shade", "--given", "facng=1")
    with pytest.raises(shadetree.InputError) as e:
        shadetree.eval("graphs/toon.shade", given={"facng": 1})
    assert f"error: {e.value}\n" == p.stderr
    assert e.value.diagnostics == str(e.value)


def test_test_counts_as_the_cli(cli):
    results = shadetree.test("graphs")
    p = cli("test", "graphs")
    passed = sum(r["passed"] for r in results)
    assert p.stdout.splitlines()[-1] == f"{passed} passed, {len(results) - passed} failed"
    assert passed > 10


def test_a_failing_test_says_where_and_what(cli):
    results = shadetree.test("tests/fixtures/failing.shade")
    failed = [r for r in results if not r["passed"]]
    assert failed, results
    f = failed[0]["failures"][0]
    assert set(f) == {"line", "source", "expected", "actual", "within"}
    assert f"tests/fixtures/failing.shade:{f['line']}:" in cli("test", "tests/fixtures/failing.shade").stderr


def test_nodes_is_the_registry(cli):
    nodes = shadetree.nodes()
    by_name = {n["name"]: n for n in nodes}
    listed = [l.split()[0] for l in cli("nodes", check=True).stdout.splitlines() if l.startswith("  ") and not l.startswith("   ")]
    assert [n["name"] for n in nodes] == listed
    ramp = by_name["ramp"]
    assert ramp["reference"] == cli("nodes", "ramp", check=True).stdout
    interp = [p for p in ramp["inputs"] if p["name"] == "interpolation"][0]
    assert "linear" in interp["type"]
    assert ramp["outputs"][0]["name"]
