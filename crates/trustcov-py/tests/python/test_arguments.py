"""Names, keyword arguments and output folders as a Python user meets them:
scenario names resolved as `trustcov run NAME` resolves them, bad values a
ValueError naming the keyword argument, folder refusals that advise
``force=True``."""

import json
import pathlib
import re
import subprocess

import pytest

import trustcov
from trustcov import Scenario

ROOT = pathlib.Path(__file__).resolve().parents[4]


def cli_summary(cli, tmp_path, *args, cwd=None):
    out = tmp_path / "cli-out"
    r = subprocess.run([str(cli), "run", *args, "--no-plots", "--quiet", "--out", str(out)],
                       capture_output=True, text=True, timeout=300, cwd=cwd)
    assert r.returncode == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    s.pop("command")
    s.pop("files")
    return s


def py_summary(r):
    s = dict(r.summary)
    s.pop("command")
    s.pop("files", None)
    return s


def test_an_example_file_runs_by_name_as_in_the_cli(cli, tmp_path):
    # scenarios/swarm-100.toml of the repository, by its name
    r = trustcov.run("swarm-100", t_end=0.1, progress=False)
    assert py_summary(r) == cli_summary(cli, tmp_path, "swarm-100", "--t-end", "0.1")
    by_file = Scenario.from_toml(ROOT / "scenarios" / "swarm-100.toml")
    assert Scenario.load("swarm-100") == by_file
    assert "swarm-100" in Scenario.example_names()
    # Simulator takes the same names
    assert trustcov.Simulator("swarm-100").n == by_file.n


def test_an_example_file_of_the_current_folder_runs_by_name(cli, tmp_path, monkeypatch):
    text = Scenario.builtin("paper-a").to_toml().replace('name = "paper-a"', 'name = "mine"')
    assert 'name = "mine"' in text
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "scenarios" / "mine.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    r = trustcov.run("mine", t_end=1.0, progress=False)
    assert r.summary["scenario"] == "mine"
    assert py_summary(r) == cli_summary(cli, tmp_path, "mine", "--t-end", "1", cwd=tmp_path)


def test_an_unknown_name_is_a_value_error_listing_the_known_scenarios():
    for call in (lambda: trustcov.run("paper-z", progress=False),
                 lambda: trustcov.Simulator("paper-z"),
                 lambda: Scenario.load("paper-z")):
        with pytest.raises(ValueError) as e:
            call()
        m = str(e.value)
        assert isinstance(e.value, trustcov.ScenarioError)
        assert "unknown scenario `paper-z`" in m, m
        assert "TOML" not in m.split(";")[0], m
        for name in Scenario.builtin_names() + ["swarm-100"]:
            assert name in m, (name, m)
        assert e.value.field is None
    # TOML text is still TOML text, and its errors still TOML errors
    with pytest.raises(trustcov.ScenarioError) as e:
        trustcov.run("name = 'x'\n[robots]\nn = -1\n", progress=False)
    assert "unknown scenario" not in str(e.value)


@pytest.mark.parametrize("seed", [-1, 2**63, 2**64, -(2**70)])
def test_a_seed_out_of_range_is_a_value_error_naming_seed(seed):
    for call in (lambda: trustcov.run("paper-a", seed=seed, progress=False),
                 lambda: trustcov.Simulator("paper-a", seed=seed),
                 lambda: Scenario.builtin("paper-a").with_overrides(seed=seed)):
        with pytest.raises(ValueError, match=r"^seed = -?\d+: must be a whole number from 0 to 9223372036854775807$"):
            call()


def test_seed_accepts_0_to_2_63_minus_1_and_refuses_other_types():
    s = Scenario.builtin("paper-a")
    assert s.with_overrides(seed=0).seed == 0
    assert s.with_overrides(seed=2**63 - 1).seed == 2**63 - 1
    with pytest.raises(TypeError, match="^seed: expected an integer, got str$"):
        s.with_overrides(seed="3")
    with pytest.raises(TypeError, match="^seed: expected an integer, got float$"):
        trustcov.run("paper-a", seed=1.5, progress=False)


@pytest.mark.parametrize("order", [-1, 0, 65, 2**64])
def test_an_order_out_of_range_is_a_value_error_naming_order(order):
    import numpy as np

    phi = lambda x, y: 1.0 + x  # noqa: E731
    with pytest.raises(ValueError, match=r"^order = -?\d+: must be a whole number from 1 to 64$"):
        trustcov.run("paper-a", t_end=0.1, density=phi, order=order, progress=False)
    with pytest.raises(ValueError, match=r"^order = "):
        trustcov.power_diagram(np.array([[0.2, 0.2], [0.7, 0.6]]), box=(0, 0, 1, 1), density=phi, order=order)


@pytest.mark.parametrize("kwargs, keyword, field", [
    ({"dt": -0.1}, "dt=-0.1", "integration.dt"),
    ({"t_end": -5.0}, "t_end=-5.0", "integration.t_end"),
    ({"t_end": float("nan")}, "t_end=nan", "integration.t_end"),
])
def test_errors_of_keyword_arguments_name_the_argument(kwargs, keyword, field):
    for call in (lambda: trustcov.run("paper-a", progress=False, **kwargs),
                 lambda: Scenario.builtin("paper-a").with_overrides(**kwargs)):
        with pytest.raises(trustcov.ScenarioError) as e:
            call()
        m = str(e.value)
        assert m.startswith(f"keyword argument {keyword}: `{field}` "), m
        assert "command line" not in m, m
        assert e.value.field == field
        assert e.value.line is None
    if "dt" in kwargs:
        with pytest.raises(trustcov.ScenarioError, match=f"^keyword argument {keyword}: "):
            trustcov.Simulator("paper-a", **kwargs)


def test_an_error_on_a_key_no_argument_sets_names_the_arguments_given():
    # heavy-ball runs only with Euler: the key at fault is the scenario's
    # integration.method, which no keyword argument sets.
    text = Scenario.builtin("paper-a").to_toml().replace('method = "euler"', 'method = "heun"')
    assert 'method = "heun"' in text
    s = Scenario.from_toml(text)
    for call in (lambda: s.with_overrides(law="heavy-ball", seed=3),
                 lambda: trustcov.run(s, law="heavy-ball", seed=3, progress=False)):
        with pytest.raises(trustcov.ScenarioError) as e:
            call()
        m = str(e.value)
        assert m.startswith("with the keyword arguments law='heavy-ball', seed=3: `integration.method` "), m
        assert "command line" not in m
        assert e.value.field == "integration.method"


def test_plot_into_a_foreign_folder_advises_force_and_force_writes_it(tmp_path):
    r = trustcov.run("paper-a", t_end=1.0, progress=False)
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    for call in (lambda: r.plot(out), lambda: r.write(out)):
        with pytest.raises(OSError) as e:
            call()
        m = str(e.value)
        assert "force=True" in m, m
        assert "--force" not in m and "--out" not in m, m
        # refused before anything was written
        assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
        assert (out / "notes.txt").read_text() == "mine"
    files = r.plot(out, force=True)
    assert (out / "summary.json").is_file()
    assert json.loads((out / "summary.json").read_text())["scenario"] == "paper-a"
    assert any(f.endswith("configuration.png") for f in files)
    # force keeps the user's file, so the folder still holds a foreign one:
    # writing again needs force again, and keeps it again
    assert (out / "notes.txt").read_text() == "mine"
    with pytest.raises(OSError):
        r.write(out)
    r.write(out, force=True)
    assert (out / "notes.txt").read_text() == "mine"


def test_the_run_docstring_names_every_law_the_parser_accepts():
    with pytest.raises(trustcov.ScenarioError) as e:
        Scenario.builtin("paper-a").with_overrides(law="nope")
    listed = re.search(r"expected (.*)$", str(e.value)).group(1)
    laws = re.split(r", | or ", listed)
    assert len(laws) == 6, laws
    doc = trustcov.run.__doc__
    for law in laws:
        assert f"``{law}``" in doc, law
        Scenario.builtin("paper-a").with_overrides(law=law)
