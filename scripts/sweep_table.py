#!/usr/bin/env python3
"""Markdown tables of a finished `trustcov sweep` (its results.csv).

    python3 scripts/sweep_table.py out/sweeps/robustness/results.csv [METRIC]

One table per scenario: a row per condition (sensor and adversary), a
column per law, each cell the mean +- standard deviation of METRIC over the
seeds (default `sensing_cost`; any metric column of results.csv works, e.g.
`honest_sensing_cost` or `w_minus_h_spread`) and the number of seeds. Uses
only the standard library, so it runs anywhere the CSV is.
"""

import csv
import statistics
import sys
from collections import OrderedDict


def condition(row):
    """The row label: the sensor model, then the adversary if there is one."""
    sensor = row.get("sensor", "quadratic")
    adversary = row.get("adversary", "none")
    if adversary != "none":
        return f"liar: {adversary}" if sensor == "quadratic" else f"{sensor}, liar: {adversary}"
    return "none" if sensor == "quadratic" else sensor


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit(__doc__)
    metric = argv[2] if len(argv) == 3 else "sensing_cost"
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{argv[1]}: no runs")
    if metric not in rows[0]:
        sys.exit(f"{argv[1]}: no column {metric!r} (columns: {', '.join(rows[0])})")
    # scenario -> condition -> law -> values, in the order of first appearance.
    table = OrderedDict()
    laws = []
    for r in rows:
        law = r.get("law", "point")
        if law not in laws:
            laws.append(law)
        cell = table.setdefault(r.get("scenario", "base"), OrderedDict()).setdefault(condition(r), {})
        cell.setdefault(law, []).append(float(r[metric]))
    for scenario, conditions in table.items():
        print(f"{scenario}: mean final {metric} +- standard deviation over seeds (n = seeds)\n")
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
    main(sys.argv)
