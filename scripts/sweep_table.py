#!/usr/bin/env python3
"""Markdown tables of a finished `trustcov sweep` (its results.csv).

    python3 scripts/sweep_table.py out/sweeps/robustness/results.csv [METRIC]

One table per scenario (the `scenario` column, or else the sweep's base
scenario, read from the plan.json beside results.csv): a row per condition
(sensor, adversary and any other swept parameter but the law), a column per
law, each cell the mean +- standard deviation of METRIC over the seeds
(default `sensing_cost`; any metric column of results.csv works, e.g.
`honest_sensing_cost` or `w_minus_h_spread`) and the number of seeds. A
parameter the sweep did not vary is the base scenario's, and is not named.
Uses only the standard library, so it runs anywhere the CSV is.
"""

import csv
import json
import os
import re
import statistics
import sys
from collections import OrderedDict


def base_scenario(csv_path):
    """The sweep's base scenario, from the spec recorded in the plan.json
    beside results.csv; None when there is no such file."""
    plan = os.path.join(os.path.dirname(os.path.abspath(csv_path)), "plan.json")
    try:
        with open(plan, encoding="utf-8") as f:
            spec = json.load(f).get("spec") or ""
    except (OSError, ValueError):
        return None
    m = re.search(r'^base\s*=\s*"((?:[^"\\]|\\.)*)"', spec, re.MULTILINE)
    return m.group(1) if m else None


def parameters(header):
    """The swept parameter columns: between `run` and `seed`."""
    return header[1:header.index("seed")] if "seed" in header else []


def condition(row, varying):
    """The row label: the sensor model, the adversary if there is one, then
    every other varying parameter but the law and the scenario."""
    parts = []
    if "sensor" in varying and row["sensor"] != "quadratic":
        parts.append(row["sensor"])
    if "adversary" in varying and row["adversary"] != "none":
        parts.append(f"liar: {row['adversary']}")
    parts += [f"{p}={row[p]}" for p in varying if p not in ("scenario", "law", "sensor", "adversary")]
    if parts:
        return ", ".join(parts)
    return "none" if "sensor" in varying or "adversary" in varying else "base scenario's"


def value(text):
    """A metric cell as a number (`converged`: true = 1, false = 0)."""
    if text in ("true", "false"):
        return 1.0 if text == "true" else 0.0
    return float(text)


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit(__doc__)
    metric = argv[2] if len(argv) == 3 else "sensing_cost"
    with open(argv[1], newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = reader.fieldnames or []
    if not rows:
        sys.exit(f"{argv[1]}: no runs")
    if metric not in header or metric in ("run", "seed") or metric in parameters(header):
        sys.exit(f"{argv[1]}: no metric column {metric!r} (columns: {', '.join(header)})")
    params = parameters(header)
    # A parameter with one value in every row (a [set] value) goes in the
    # heading, not in the row labels.
    varying = [p for p in params if len({r[p] for r in rows}) > 1]
    fixed = ", ".join(f"{p} = {rows[0][p]}" for p in params if p not in varying and p not in ("scenario", "law"))
    base = base_scenario(argv[1]) or "base scenario"
    # scenario -> condition -> law -> values, in the order of first appearance.
    table = OrderedDict()
    laws = []
    for r in rows:
        law = r["law"] if "law" in params else "base scenario's law"
        if law not in laws:
            laws.append(law)
        scenario = r["scenario"] if "scenario" in params else base
        cell = table.setdefault(scenario, OrderedDict()).setdefault(condition(r, varying), {})
        try:
            cell.setdefault(law, []).append(value(r[metric]))
        except ValueError:
            sys.exit(f"{argv[1]}: run {r['run']}: {metric} = {r[metric]!r} is not a number")
    for scenario, conditions in table.items():
        title = f"{scenario} ({fixed})" if fixed else scenario
        print(f"{title}: mean final {metric} ± standard deviation over seeds (n = seeds)\n")
        print("| condition | " + " | ".join(laws) + " |")
        print("|---|" + "---|" * len(laws))
        for name, by_law in conditions.items():
            cells = []
            for law in laws:
                xs = by_law.get(law, [])
                if not xs:
                    cells.append("—")
                elif len(xs) == 1:
                    cells.append(f"{xs[0]:.3f} (n=1)")
                else:
                    cells.append(f"{statistics.fmean(xs):.3f} ± {statistics.stdev(xs):.3f} (n={len(xs)})")
            print(f"| {name} | " + " | ".join(cells) + " |")
        print()


if __name__ == "__main__":
    try:
        main(sys.argv)
    except BrokenPipeError:
        # A closed pipe (`| head`) ends the output quietly, as Unix tools do.
        sys.stderr.close()
        sys.exit(0)
