"""run(): the same records as `trustcov run`, and the paper's properties."""

import csv
import json
import subprocess

import numpy as np
import pytest

import trustcov


def cli_run(cli, tmp_path, *args):
    out = tmp_path / "cli"
    r = subprocess.run([str(cli), "run", *args, "--no-plots", "--quiet", "--out", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.parametrize("args", [("paper-a",), ("paper-c", "--law", "boundary", "--t-end", "5", "--seed", "3")])
def test_summary_equals_cli(cli, tmp_path, args):
    out = cli_run(cli, tmp_path, *args)
    kw = {}
    if len(args) > 1:
        kw = {"law": "boundary", "t_end": 5.0, "seed": 3}
    r = trustcov.run(args[0], progress=False, **kw)
    cli_summary = json.loads((out / "summary.json").read_text())
    # Provenance differs by design: the CLI records its command line and the
    # digests of the files it wrote; an in-memory run has neither.
    assert cli_summary.pop("command").startswith("trustcov run ")
    assert set(cli_summary.pop("files")) == {"trajectory.csv", "metrics.csv"}
    py_summary = dict(r.summary)
    assert py_summary.pop("command") == ""
    py_summary.pop("files", None)
    assert py_summary["trustcov_version"] == trustcov.__version__
    assert py_summary == cli_summary
    # trajectory.csv and metrics.csv: same values (empty cx/cy are NaN here)
    with open(out / "metrics.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(r.metrics["t"])
    for name in ("t", "cost_W", "cost_H", "sensing_cost", "w_minus_h_spread", "max_centroid_distance"):
        assert [float(row[name]) for row in rows] == r.metrics[name].tolist()
    with open(out / "trajectory.csv") as f:
        traj = list(csv.DictReader(f))
    for name in ("x", "y", "w", "h", "mass"):
        assert [float(row[name]) for row in traj] == r.trajectory[name].tolist()


def test_paper_a_properties():
    r = trustcov.run("paper-a", progress=False)
    s = r.summary
    # Theorem 1: W never increases; the weights reach consensus on w - h.
    assert s["metrics"]["cost_W_max_increase"] <= 1e-12
    assert np.all(np.diff(r.metrics["cost_W"]) <= 1e-12)
    assert s["metrics"]["w_minus_h_spread_final"] < 1e-3
    # The low-health robot (paper's robot 2 = index 1) ends with the lowest weight.
    assert int(np.argmin(s["final"]["w"])) == 1
    assert r.weights.shape == (len(r.times), 10)
    assert r.positions.shape == (len(r.times), 10, 2)
    np.testing.assert_array_equal(r.weights[-1], s["final"]["w"])


def test_to_pandas_and_plot(tmp_path):
    pd = pytest.importorskip("pandas")
    r = trustcov.run("paper-a", t_end=2.0, progress=False)
    frames = r.to_pandas()
    assert isinstance(frames["trajectory"], pd.DataFrame)
    assert list(frames["metrics"].columns) == list(r.metrics)
    assert len(frames["trajectory"]) == 10 * len(frames["metrics"])
    files = r.plot(tmp_path / "out")
    names = {p.rsplit("/", 1)[-1] for p in files}
    assert {"cost.png", "weights.png", "configuration.png"} <= names
    assert (tmp_path / "out" / "summary.json").exists()
    assert (tmp_path / "out" / "report.html").exists()


def test_progress_callback_sees_every_check_and_the_end():
    seen = []
    trustcov.run("paper-a", t_end=1.0, progress=lambda s, t: seen.append((s, t)))
    assert seen[-1] == (100, 100)
    assert all(t == 100 for _, t in seen)


def test_progress_exception_stops_the_run():
    def boom(step, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        trustcov.run("paper-a", progress=boom)


def test_python_sensor_equal_to_quadratic_gives_the_same_run():
    alpha = 1.0

    def quadratic(robot, position, health, q):
        dx, dy = q[0] - position[0], q[1] - position[1]
        return -alpha * ((dx * dx + dy * dy) - health)

    builtin = trustcov.run("paper-a", t_end=3.0, progress=False)
    custom = trustcov.run("paper-a", t_end=3.0, progress=False, sensor=quadratic)
    # The point law (eq. 14) uses readings at edge midpoints: same arithmetic.
    assert custom.summary == builtin.summary
    # The boundary law integrates readings along edges (Gauss-Legendre here,
    # closed form in the built-in model): equal to round-off.
    b = trustcov.run("paper-a", law="boundary", t_end=3.0, progress=False)
    c = trustcov.run("paper-a", law="boundary", t_end=3.0, progress=False, sensor=quadratic)
    np.testing.assert_allclose(c.weights, b.weights, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(c.positions, b.positions, rtol=1e-9, atol=1e-12)


def test_python_sensor_errors_propagate():
    def broken(robot, position, health, q):
        raise KeyError("no sensor")

    with pytest.raises(KeyError, match="no sensor"):
        trustcov.run("paper-a", t_end=1.0, progress=False, sensor=broken)


def test_python_density_matches_builtin_gaussian():
    # Scenario C's density (two Gaussians on a floor) as a Python callable.
    def phi(x, y):
        g = lambda mx, my: np.exp(-((x - mx) ** 2 + (y - my) ** 2) / (2 * 1.5**2))
        return 0.05 + g(7.5, 7.5) + g(2.5, 2.5)

    exact = trustcov.run("paper-c", t_end=1.0, progress=False)
    quad = trustcov.run("paper-c", t_end=1.0, progress=False, density=phi, order=12)
    np.testing.assert_allclose(quad.positions, exact.positions, rtol=1e-7)
    np.testing.assert_allclose(quad.weights, exact.weights, rtol=1e-7)


def test_simulator_steps_match_run():
    r = trustcov.run("paper-a", t_end=0.5, progress=False)
    sim = trustcov.Simulator("paper-a")
    assert sim.n == 10 and sim.time == 0.0
    np.testing.assert_array_equal(sim.positions, r.positions[0])
    sim.step(50)
    assert sim.steps == 50 and sim.time == r.summary["final"]["t"]
    np.testing.assert_array_equal(sim.positions, np.array(r.summary["final"]["p"]))
    np.testing.assert_array_equal(sim.weights, r.summary["final"]["w"])
    cells = sim.cells
    assert cells.areas.sum() == pytest.approx(100.0)
    np.testing.assert_array_equal(cells.masses, r.summary["final"]["mass"])
    # Velocities are eq. (8): k_p (C - p).
    np.testing.assert_allclose(sim.velocities, cells.centroids - sim.positions, rtol=1e-12, atol=1e-15)
    assert sim.state["weights"].shape == (10,)


def test_simulator_accepts_measured_positions():
    sim = trustcov.Simulator("paper-a")
    p = sim.positions.copy()
    p[0] = [5.0, 5.0]
    sim.set_positions(p)
    assert sim.positions[0].tolist() == [5.0, 5.0]
    assert sim.cells.cell(0).area > 0
    p[0] = [50.0, 5.0]
    with pytest.raises(trustcov.GeometryError, match=r"positions\[0\]"):
        sim.set_positions(p)
