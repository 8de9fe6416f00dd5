"""power_diagram of n random sites from Python, against scipy.spatial.Voronoi.

    python crates/trustcov-py/bench/bench_diagram.py [n] [repeats]

Sites: uniform in the unit square, weights uniform in [0, 0.5/n] (as the
Rust pipeline bench and the `random_diagram` example), and the same sites
unweighted. trustcov's figure is the whole call: every cell clipped to the
square, with its vertices, neighbor edges (lengths, midpoints), area, mass
and centroid, returned as numpy arrays. scipy's Voronoi (Qhull) gives the
unbounded, unweighted diagram (vertices and ridges; no clipping to the
square, no areas, masses or centroids, which a user would then compute in
Python). Prints the min and median of the repeats.
"""

import statistics
import sys
import time

import numpy as np

import trustcov


def timed(f, repeats):
    f()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    rng = np.random.default_rng(7)
    points = rng.uniform(0.0, 1.0, size=(n, 2))
    weights = rng.uniform(0.0, 0.5 / n, size=n)
    box = (0.0, 0.0, 1.0, 1.0)
    rows = [
        ("trustcov.power_diagram, weighted", lambda: trustcov.power_diagram(points, weights, box=box)),
        ("trustcov.power_diagram, unweighted", lambda: trustcov.power_diagram(points, box=box)),
    ]
    try:
        from scipy.spatial import Voronoi

        rows.append(("scipy.spatial.Voronoi (Qhull), unweighted", lambda: Voronoi(points)))
    except ImportError:
        print("(scipy not installed: pip install scipy)")
    d = trustcov.power_diagram(points, weights, box=box)
    print(f"n = {n}: total area {d.areas.sum():.15f}, {d.n_empty} empty cells, "
          f"{len(d.vertices) / n:.2f} vertices and {len(d.neighbors) / n:.2f} neighbors per cell")
    for name, f in rows:
        best, median = timed(f, repeats)
        print(f"{name:45s} min {best * 1e3:8.1f} ms   median {median * 1e3:8.1f} ms")


if __name__ == "__main__":
    main()
