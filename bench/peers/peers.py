"""The Python-driven peers of the peer benchmark (bench/peers/run.sh).

    python peers.py cgal  SITES.bin REPEATS   # CGAL Regular_triangulation_2, insertion only
    python peers.py qhull SITES.bin REPEATS   # scipy.spatial.ConvexHull of the lifted points

Each prints one JSON line: every run's seconds, the best (wall and CPU), resident memory
before the first run and at the peak (MiB, from /proc/self/status), and a
count to check against trustcov's non-empty cells.  Sites are the
little-endian f64 triples (x, y, w) written by `trustcov-peer sites`; loading
and converting them to the library's input types is outside the timed region.
"""

import json
import sys
import time

import numpy as np


def vm_mib(field):
    """A Vm* field of /proc/self/status in MiB (VmRSS: now, VmHWM: peak)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def load(path):
    return np.fromfile(path, dtype="<f8").reshape(-1, 3)


def time_cgal(sites, repeats):
    """CGAL's 2-D regular triangulation of the weighted points (weight w:
    power distance |q - p|^2 - w, trustcov's convention), built by one range
    insertion (CGAL spatially sorts the range first).  The Python list of
    Weighted_point_2 is built before the clock starts; the triangulation is
    destroyed after it stops."""
    from CGAL.CGAL_Kernel import Point_2, Weighted_point_2
    from CGAL.CGAL_Triangulation_2 import Regular_triangulation_2

    points = [Weighted_point_2(Point_2(float(x), float(y)), float(w)) for x, y, w in sites]
    rss_before = vm_mib("VmRSS")
    runs, cpu, visible = [], [], 0
    for _ in range(max(1, repeats)):
        rt = Regular_triangulation_2()
        cpu_start, start = time.process_time(), time.perf_counter()
        rt.insert(points)
        runs.append(time.perf_counter() - start)
        cpu.append(time.process_time() - cpu_start)
        visible = rt.number_of_vertices()
        del rt
    return {"peer": "cgal", "threads": 1, "n": len(sites), "best_s": min(runs), "runs_s": runs,
            "best_cpu_s": min(cpu),
            "rss_before_mib": rss_before, "peak_mib": vm_mib("VmHWM"),
            "nonempty_cells": visible}


def time_qhull(sites, repeats):
    """Qhull's 3-D convex hull of the lifted points (x, y, x^2 + y^2 - w):
    its lower facets are the regular triangulation (the power diagram's
    dual).  Lifting is outside the timed region."""
    from scipy.spatial import ConvexHull

    lifted = np.column_stack([sites[:, 0], sites[:, 1],
                              sites[:, 0] ** 2 + sites[:, 1] ** 2 - sites[:, 2]])
    rss_before = vm_mib("VmRSS")
    runs, cpu, lower = [], [], 0
    for _ in range(max(1, repeats)):
        cpu_start, start = time.process_time(), time.perf_counter()
        hull = ConvexHull(lifted)
        runs.append(time.perf_counter() - start)
        cpu.append(time.process_time() - cpu_start)
        down = hull.equations[:, 2] < 0
        lower = int(np.unique(hull.simplices[down]).size)
        del hull
    return {"peer": "qhull", "threads": 1, "n": len(sites), "best_s": min(runs), "runs_s": runs,
            "best_cpu_s": min(cpu),
            "rss_before_mib": rss_before, "peak_mib": vm_mib("VmHWM"),
            "nonempty_cells": lower}


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("cgal", "qhull"):
        sys.exit("usage: peers.py cgal|qhull SITES.bin REPEATS")
    sites = load(sys.argv[2])
    peer = {"cgal": time_cgal, "qhull": time_qhull}[sys.argv[1]]
    print(json.dumps(peer(sites, int(sys.argv[3]))))


if __name__ == "__main__":
    main()
