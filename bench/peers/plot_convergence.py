"""Plots the convergence study (trustcov-peer convergence) to
docs/figures/convergence_vs_n.png.

    .venv/bin/python plot_convergence.py results/convergence.jsonl results docs/figures/convergence_vs_n.png

Left: the w - h spread against simulated time for each n (log scale).
Right: time to a spread of 1e-3 against the hop diameter D (final graph),
log-log, with the power-law fit t = c D^p through the runs that reached the
tolerance and, for a capped run, the range between that fit and plain D^2
scaling from the largest measured run (the run itself is a lower bound).
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    summary_path, series_dir, out = sys.argv[1:4]
    runs = [json.loads(l) for l in open(summary_path) if l.strip()]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    measured = []
    for r in runs:
        d = np.loadtxt(f"{series_dir}/convergence_series_{r['n']}.csv", delimiter=",", skiprows=1)
        t, s = d[:, 0], d[:, 1]
        ax1.semilogy(t, s, label=f"n = {r['n']:,}" + ("" if r["reached"] else " (capped)"))
        if r["reached"]:
            measured.append((r["hop_diameter_final"], r["t_reached_s"], r["n"]))
    ax1.axhline(1e-3, color="grey", lw=0.8, ls="--")
    ax1.set_xscale("log")
    ax1.set_xlabel("simulated time t (s)")
    ax1.set_ylabel("spread max(w - h) - min(w - h)")
    ax1.set_title("trust consensus at fixed density (10 robots / 100 m²)")
    ax1.legend(fontsize=8)
    D = np.array([m[0] for m in measured], float)
    T = np.array([m[1] for m in measured], float)
    p, logc = np.polyfit(np.log(D), np.log(T), 1)
    c = np.exp(logc)
    ax2.loglog(D, T, "o", label="measured")
    for r in runs:
        if r["reached"]:
            continue
        dd_ = r["hop_diameter_final"]
        lo, hi = c * dd_**p, T[-1] * (dd_ / D[-1]) ** 2
        r["t_powerlaw_estimate_s"], r["t_d2_estimate_s"] = lo, hi
        ax2.errorbar([dd_], [np.sqrt(lo * hi)], yerr=[[np.sqrt(lo * hi) - lo], [hi - np.sqrt(lo * hi)]],
                     fmt="s", mfc="none", capsize=3,
                     label=f"n = {r['n']:,}: estimate (run capped at t = {r['t_stopped_s']:.0f} s, spread {r['spread_at_stop']:.2f})")
    dd = np.linspace(min(D) * 0.8, max([r["hop_diameter_final"] for r in runs]) * 1.2, 100)
    ax2.loglog(dd, c * dd**p, "-", lw=0.8, label=f"fit t = {c:.1f} D^{p:.2f}")
    ax2.loglog(dd, T[-1] * (dd / D[-1]) ** 2, ":", lw=0.8, label="∝ D² through n = 1,000")
    for dd_, tt, n in measured:
        ax2.annotate(f"n={n:,}", (dd_, tt), textcoords="offset points", xytext=(5, -10), fontsize=8)
    ax2.set_xlabel("hop diameter D of the neighbor graph (at the end)")
    ax2.set_ylabel("time to spread < 1e-3 (s)")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(json.dumps({"fit_c": c, "fit_p": p, "runs": runs}))


if __name__ == "__main__":
    main()
