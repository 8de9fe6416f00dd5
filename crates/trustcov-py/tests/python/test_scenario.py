"""Scenario: loading, round trips, and the CLI's validation errors."""

import subprocess

import pytest

import trustcov
from trustcov import Scenario, ScenarioError


def test_builtin_round_trips_through_toml_and_dict():
    a = Scenario.builtin("paper-a")
    assert a.n == 10 and a.law == "point" and a.seed == 4
    assert Scenario.from_toml(a.to_toml()) == a
    assert Scenario.from_dict(a.to_dict()) == a
    assert set(Scenario.builtin_names()) == {"paper-a", "paper-b", "paper-c"}


def test_from_file(tmp_path):
    p = tmp_path / "my.toml"
    p.write_text(Scenario.builtin("paper-b").to_toml())
    assert Scenario.from_toml(p) == Scenario.builtin("paper-b")
    assert Scenario.from_toml(str(p)) == Scenario.builtin("paper-b")
    with pytest.raises(ScenarioError, match="(?i)no such file"):
        Scenario.from_toml(tmp_path / "missing.toml")


def test_pickles():
    import pickle

    a = Scenario.builtin("paper-c").with_overrides(t_end=3.0, seed=9)
    assert pickle.loads(pickle.dumps(a)) == a


@pytest.mark.parametrize(
    "table,key,value",
    [
        ("robots", "n", 0),
        ("control", "k_p", -1.0),
        ("integration", "dt", 5.0),
        ("robots", "h", [1.0, 2.0]),
        ("environment", "box", [0.0, 0.0, -1.0, 10.0]),
    ],
)
def test_invalid_values_raise_scenario_error_naming_the_field(cli, tmp_path, table, key, value):
    d = Scenario.builtin("paper-a").to_dict()
    d[table][key] = value
    with pytest.raises(ScenarioError) as err:
        Scenario.from_dict(d)
    assert err.value.field is not None and err.value.field.startswith(f"{table}.")
    assert isinstance(err.value, ValueError)
    # The same values in a file: the CLI rejects it with the same message
    # (exit code 2, nothing written), and from_toml raises the same error.
    path = tmp_path / "bad.toml"
    path.write_text(_to_toml(d))
    with pytest.raises(ScenarioError) as text_err:
        Scenario.from_toml(path)
    r = subprocess.run([str(cli), "run", str(path), "--no-plots", "--quiet", "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert str(text_err.value) in r.stderr
    assert text_err.value.field == err.value.field
    assert not (tmp_path / "o").exists()


def _to_toml(d):
    """Minimal TOML writer for scenario dicts (tables of scalars and arrays)."""
    import json

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        raise TypeError(v)

    top = [f"{k} = {val(v)}" for k, v in d.items() if not isinstance(v, dict)]
    tables = [f"[{k}]\n" + "\n".join(f"{kk} = {val(vv)}" for kk, vv in v.items()) for k, v in d.items() if isinstance(v, dict)]
    return "\n".join(top) + "\n" + "\n".join(tables) + "\n"


def test_unknown_key_and_syntax_errors():
    d = Scenario.builtin("paper-a").to_dict()
    d["robots"]["colour"] = "red"
    with pytest.raises(ScenarioError, match="colour"):
        Scenario.from_dict(d)
    with pytest.raises(ScenarioError, match="line"):
        Scenario.from_toml("name = 'x'\n[robots\n")
    with pytest.raises(ScenarioError, match="unknown scenario"):
        Scenario.builtin("paper-z")


def test_overrides_are_validated():
    with pytest.raises(ScenarioError, match="t_end"):
        trustcov.run("paper-a", t_end=-1.0, progress=False)
    with pytest.raises(ScenarioError, match="law"):
        trustcov.run("paper-a", law="nonsense", progress=False)
