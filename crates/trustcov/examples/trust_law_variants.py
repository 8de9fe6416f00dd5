"""Plots the trust-law variant study (the `trust_law_variants` example) to
docs/figures/trust_law_variants.png.

    cargo run --release -p trustcov --example trust_law_variants -- 10 100 1000 --series DIR > DIR/runs.jsonl
    python trust_law_variants.py DIR docs/figures/trust_law_variants.png

Left: the w - h spread against the step for n = 1,000 (frozen positions,
every law at half its Euler stability limit). Middle: W minus its final
value along the same runs (log scale: it only goes down). Right: steps to a
spread of 1e-3 against n, log-log.
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

LAWS = [
    ("point f=0.5", "point (eq. 14)"),
    ("metropolis f=0.5", "Metropolis weights"),
    ("heavy-ball f=0.5", "heavy-ball on the flow"),
    ("heavy-ball f=0.5 lambda_2/4", "heavy-ball, lambda_2 / 4"),
]


def main():
    d, out = sys.argv[1:3]
    runs = [json.loads(l) for l in open(f"{d}/runs.jsonl") if l.strip()]
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.2))
    for key, label in LAWS:
        s = np.loadtxt(f"{d}/variants_1000_{key.replace(' ', '_').replace('=', '_').replace('/', '_')}.csv",
                       delimiter=",", skiprows=1)
        a1.semilogy(s[:, 0], s[:, 1], label=label)
        a2.semilogy(s[:-1, 0], s[:-1, 2] - s[-1, 2], label=label)
        pts = sorted((r["n"], r["steps"]) for r in runs if r["law"] == key)
        a3.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
    a1.axhline(1e-3, color="grey", lw=0.8, ls="--")
    a1.set(xlabel="step", ylabel="spread of w - h", title="n = 1,000, half the stability limit")
    a2.set(xlabel="step", ylabel="W - W(end)", title="W along the same runs")
    a3.set(xlabel="n", ylabel="steps to spread 1e-3", title="steps vs n (frozen positions)")
    for a in (a1, a2, a3):
        a.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=8)
    a3.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
