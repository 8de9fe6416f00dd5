"""power_diagram: exact agreement with `trustcov diagram`, and independent
truths (areas sum to |Q|, closed-form two-site cells, neighbor symmetry)."""

import json
import subprocess

import numpy as np
import pytest

import trustcov


def cli_json(cli, tmp_path, points, weights, args):
    csv = tmp_path / "sites.csv"
    rows = ["x,y,w"] + [f"{x!r},{y!r},{w!r}" for (x, y), w in zip(points.tolist(), weights.tolist())]
    csv.write_text("\n".join(rows) + "\n")
    out = subprocess.run([str(cli), "diagram", str(csv), *args], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)["cells"]


def assert_equal_to_cli(d, cells):
    """Every number of the CLI's JSON equals the binding's, bit for bit."""
    assert len(cells) == len(d)
    for i, c in enumerate(cells):
        mine = d.cell(i)
        assert c["site"] == i
        assert c["area"] == mine.area
        assert c["mass"] == mine.mass
        if c["centroid"] is None:
            assert mine.centroid is None
        else:
            assert c["centroid"] == mine.centroid.tolist()
        assert c["vertices"] == mine.vertices.tolist()
        assert [n["site"] for n in c["neighbors"]] == mine.neighbors.tolist()
        assert [n["length"] for n in c["neighbors"]] == mine.edge_lengths.tolist()
        assert [n["midpoint"] for n in c["neighbors"]] == mine.edge_midpoints.tolist()


@pytest.mark.parametrize("seed", range(6))
def test_agrees_with_cli_on_random_cases(cli, tmp_path, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 300))
    points = rng.uniform(0.0, 10.0, size=(n, 2))
    weights = rng.uniform(0.0, 2.0, size=n) if seed % 2 else np.zeros(n)
    d = trustcov.power_diagram(points, weights, box=(0, 0, 10, 10))
    assert_equal_to_cli(d, cli_json(cli, tmp_path, points, weights, ["--box", "0,0,10,10"]))
    # Independent truth: the cells partition Q.
    assert d.areas.sum() == pytest.approx(100.0, rel=1e-12)
    assert np.allclose(d.masses, d.areas, rtol=1e-12, atol=1e-12)


def test_agrees_with_cli_on_polygon_and_gaussian_density(cli, tmp_path):
    rng = np.random.default_rng(42)
    hexagon = np.array([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 7)[:-1]]) * 5 + 5
    points = 5 + rng.uniform(-3, 3, size=(40, 2))
    weights = rng.uniform(0, 1, size=40)
    density = {"kind": "gaussian-mixture", "floor": 0.05, "components": [{"mean": [6.0, 6.0], "sigma": 1.5}]}
    toml = tmp_path / "density.toml"
    toml.write_text('[density]\nkind = "gaussian-mixture"\nfloor = 0.05\ncomponents = [{ mean = [6.0, 6.0], sigma = 1.5 }]\n')
    d = trustcov.power_diagram(points, weights, polygon=hexagon, density=density)
    polygon_arg = ";".join(f"{x!r},{y!r}" for x, y in hexagon.tolist())
    assert_equal_to_cli(d, cli_json(cli, tmp_path, points, weights, ["--polygon", polygon_arg, "--density", str(toml)]))
    # |hexagon| = 3 sqrt(3)/2 r^2
    assert d.areas.sum() == pytest.approx(1.5 * np.sqrt(3) * 25, rel=1e-12)


def test_two_sites_closed_form():
    # Bisector of |q - p1|^2 - 4 = |q - p2|^2 at x = 16/3 (README example).
    d = trustcov.power_diagram([[2, 5], [8, 5]], weights=[4, 0], box=(0, 0, 10, 10))
    assert d.areas[0] == pytest.approx(160 / 3, rel=1e-14)
    assert d.centroids[0] == pytest.approx([8 / 3, 5], rel=1e-14)
    assert d.neighbors.tolist() == [1, 0]
    assert d.edge_lengths == pytest.approx([10, 10])


def test_csr_layout_and_neighbor_symmetry():
    rng = np.random.default_rng(7)
    points = rng.uniform(0, 1, size=(500, 2))
    d = trustcov.power_diagram(points, rng.uniform(0, 1e-3, 500), box=(0, 0, 1, 1))
    assert d.vertex_offsets[0] == 0 and d.vertex_offsets[-1] == len(d.vertices)
    assert d.neighbor_offsets[-1] == len(d.neighbors) == len(d.edge_lengths)
    pairs = {(i, int(j)) for i in range(len(d)) for j in d.cell(i).neighbors}
    assert all((j, i) in pairs for i, j in pairs)
    # Shoelace from the CSR vertices equals the reported area.
    for i in range(0, 500, 37):
        v = d.cell(i).vertices
        x, y = v[:, 0], v[:, 1]
        assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(d.areas[i], rel=1e-9)


def test_dominated_site_has_empty_cell_with_nan_centroid():
    d = trustcov.power_diagram([[5, 5], [5.1, 5]], weights=[100, 0], box=(0, 0, 10, 10))
    assert d.n_empty == 1
    assert np.isnan(d.centroids[1]).all()
    assert d.cell(1).centroid is None and d.cell(1).is_empty


def test_python_density_quadrature():
    # phi(x, y) = x: exact mass and centroid of a box cell.
    d = trustcov.power_diagram([[5, 5]], box=(0, 0, 10, 10), density=lambda x, y: x)
    assert d.masses[0] == pytest.approx(500.0, rel=1e-12)
    assert d.centroids[0] == pytest.approx([20 / 3, 5.0], rel=1e-12)
    # A Gaussian bump: the quadrature matches the exact Gaussian moments.
    exact = trustcov.power_diagram(
        [[2, 2], [7, 6]], box=(0, 0, 10, 10),
        density={"kind": "gaussian-mixture", "floor": 0.01, "components": [{"mean": [4.0, 5.0], "sigma": 2.0}]},
    )
    quad = trustcov.power_diagram(
        [[2, 2], [7, 6]], box=(0, 0, 10, 10), order=16,
        density=lambda x, y: 0.01 + np.exp(-((x - 4) ** 2 + (y - 5) ** 2) / 8),
    )
    assert quad.masses == pytest.approx(exact.masses, rel=1e-6)
    assert quad.centroids == pytest.approx(exact.centroids, rel=1e-6)


def test_bad_input_names_the_problem():
    with pytest.raises(trustcov.GeometryError, match="site 1.*outside"):
        trustcov.power_diagram([[1, 1], [11, 1]], box=(0, 0, 10, 10))
    with pytest.raises(trustcov.GeometryError, match="clockwise"):
        trustcov.power_diagram([[1, 1]], polygon=[[0, 0], [0, 10], [10, 10], [10, 0]])
    with pytest.raises(trustcov.GeometryError, match="weights"):
        trustcov.power_diagram([[1, 1]], weights=[1, 2], box=(0, 0, 10, 10))
    with pytest.raises(trustcov.GeometryError, match="not finite"):
        trustcov.power_diagram([[1, np.nan]], box=(0, 0, 10, 10))
    with pytest.raises(trustcov.DensityError, match="sigma"):
        trustcov.power_diagram([[1, 1]], box=(0, 0, 10, 10),
                               density={"kind": "gaussian-mixture", "floor": 0.05, "components": [{"mean": [1.0, 1.0], "sigma": -1.0}]})
    with pytest.raises(trustcov.DensityError, match="non-negative"):
        trustcov.power_diagram([[1, 1]], box=(0, 0, 10, 10), density=lambda x, y: x - 5)
    with pytest.raises(ZeroDivisionError):
        trustcov.power_diagram([[1, 1]], box=(0, 0, 10, 10), density=lambda x, y: 1 / 0)
    assert issubclass(trustcov.GeometryError, ValueError)
