"""Turns bench/peers/data/results.jsonl into the markdown of results.md."""

import datetime
import json
import os
import re
import subprocess
import sys


def best_per_peer(rows):
    """One row per (sites, n, peer): the best wall and the best CPU seconds
    over that peer's processes, the largest peak memory, and how many
    processes there were."""
    merged = {}
    for r in rows:
        k = (r["dist"], r["n"], r["label"])
        if k not in merged:
            merged[k] = dict(r, processes=1)
            continue
        m = merged[k]
        m["best_s"] = min(m["best_s"], r["best_s"])
        m["best_cpu_s"] = min(m["best_cpu_s"], r["best_cpu_s"])
        m["peak_mib"] = max(m["peak_mib"], r["peak_mib"])
        m["processes"] += 1
    return list(merged.values())


def main():
    rows = best_per_peer([json.loads(l) for l in open(sys.argv[1]) if l.strip()])
    cli_note = sys.argv[2] if len(sys.argv) > 2 else ""
    lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
    model = next((l.split(":", 1)[1].strip() for l in lscpu if l.startswith("Model name")), "?")
    cores = os.cpu_count()
    load = open("/proc/loadavg").read().split()[:3]
    print(f"# Peer benchmark results\n")
    print(f"{datetime.date.today()}, {model}, {cores} cores; load average at the end "
          f"{' '.join(load)} (other jobs share the cores: the CPU columns are the "
          f"load-independent figures).\n")
    print("trustcov: diagram + neighbor edges + mass and centroid of every cell (2 threads, and 1). "
          "CGAL: `Regular_triangulation_2` range insertion only. Qhull: `scipy.spatial.ConvexHull` "
          "of (x, y, x^2 + y^2 - w) only. voro++: container + insertion + every cell with "
          "neighbors, volume, centroid (3-D slab). Best of K runs (the `runs` column) in each of P processes "
          "(P: the `proc` column; the processes of trustcov and CGAL interleaved); file loading excluded. "
          "`ratio` = trustcov / peer (below 1: trustcov faster): wall ratio with trustcov on 2 threads, "
          "CPU ratio with trustcov on 1 thread.\n")
    print("| sites | n | peer | threads | proc | runs | wall s | CPU s | µs/cell (wall) | peak MiB | ratio wall | ratio CPU | non-empty cells |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    key = lambda r: (r["dist"], r["n"])
    for dist, n in sorted({key(r) for r in rows}, key=lambda k: (k[0] != "uniform", k[1])):
        group = [r for r in rows if key(r) == (dist, n)]
        tc = next((r for r in group if r["label"] == "trustcov"), None)
        tc1 = next((r for r in group if r["label"] == "trustcov-1t"), None)
        for r in group:
            lab = r["label"]
            rw = "" if lab.startswith("trustcov") or not tc else f"{tc['best_s'] / r['best_s']:.2f}"
            rc = "" if lab.startswith("trustcov") or not tc1 else f"{tc1['best_cpu_s'] / r['best_cpu_s']:.2f}"
            print(f"| {dist} | {n:,} | {lab} | {r['threads']} | {r['processes']} | {len(r.get('runs_s', [])) or '?'} | {r['best_s']:.4f} | {r['best_cpu_s']:.4f} | "
                  f"{r['best_s'] / n * 1e6:.2f} | {r['peak_mib']:.0f} | {rw} | {rc} | {r['nonempty_cells']:,} |")
    if cli_note:
        print(f"\n{cli_note}")
    targets(rows, cli_note)


# Issue 10's run: trustcov's 1e6 diagram + moments were to take under 0.7 s
# where CGAL's insertion took 0.94 s, so the target as a ratio is 0.7 / 0.94.
ISSUE_1E6_SECONDS = 0.7
ISSUE_1E6_CGAL_SECONDS = 0.94


def targets(rows, cli_note):
    """Prints issue 10's targets against this run's figures (those that the
    run measured): each as the issue writes it and, for the 1e6 time, also
    as the ratio to CGAL that it was set from, which carries over to other
    machines."""
    def row(dist, n, label):
        return next((r for r in rows if (r["dist"], r["n"], r["label"]) == (dist, n, label)), None)

    lines = []
    tc, cgal = row("uniform", 100_000, "trustcov"), row("uniform", 100_000, "cgal")
    if tc and cgal:
        ratio = tc["best_s"] / cgal["best_s"]
        lines.append(("1e5 uniform: diagram + moments at most 0.8x CGAL",
                      f"{ratio:.2f}x ({tc['best_s']:.4f} s against {cgal['best_s']:.4f} s)", ratio <= 0.8))
    tc, cgal = row("uniform", 1_000_000, "trustcov"), row("uniform", 1_000_000, "cgal")
    if tc:
        lines.append(("1e6 uniform: diagram + moments under 0.7 s", f"{tc['best_s']:.3f} s",
                      tc["best_s"] < ISSUE_1E6_SECONDS))
        if cgal:
            ratio, wanted = tc["best_s"] / cgal["best_s"], ISSUE_1E6_SECONDS / ISSUE_1E6_CGAL_SECONDS
            lines.append((f"the same as a ratio: under {wanted:.2f}x CGAL (0.7 s against the issue's 0.94 s)",
                          f"{ratio:.2f}x (CGAL {cgal['best_s']:.3f} s)", ratio < wanted))
        lines.append(("1e6 uniform: peak memory under 1.5 GB", f"{tc['peak_mib']:.0f} MiB",
                      tc["peak_mib"] * 2 ** 20 < 1.5e9))
    rss = re.search(r"peak memory ([\d.]+) GiB", cli_note or "")
    if rss:
        gib = float(rss.group(1))
        lines.append(("`trustcov diagram` of 1e6 sites under 2 GB", f"{gib:.2f} GiB", gib * 2 ** 30 < 2e9))
    for dist in ("uniform", "clustered"):
        per_cell = [r["best_s"] / r["n"] for r in rows if r["dist"] == dist and r["label"] == "trustcov"]
        if len(per_cell) >= 2:
            spread = max(per_cell) / min(per_cell)
            lines.append((f"{dist}: time per cell flat within 1.5x over the sizes run",
                          f"{spread:.2f}x", spread <= 1.5))
    if not lines:
        return
    print("\n## Issue 10's targets in this run\n")
    print("| target | this run | met |")
    print("|---|---|---|")
    for target, measured, met in lines:
        print(f"| {target} | {measured} | {'yes' if met else 'no'} |")


if __name__ == "__main__":
    main()
