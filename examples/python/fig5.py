# %% [markdown]
# # Fig. 5 of Pierson & Schwager, from Python
#
# Scenario A of the paper: ten robots, robot 2 with a degraded sensor
# (h = 0.2). Fig. 5 shows, left, the global sensing cost over time (the cost
# W of eq. 4, which Theorem 1 says never increases) and, right, the trust
# weights over time, robot 2 in green and the rest of the group in blue.
# This script draws the same two panels from `trustcov.run`, plus `w - h`
# (which the weights' consensus is about) as a third panel.
#
# Run it with `python examples/python/fig5.py [OUT.png]` once the package is
# installed (`pip install ./crates/trustcov-py`).

# %%
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import trustcov

# %% The run: the built-in scenario A (seed 4), the point law (eq. 14).
result = trustcov.run("paper-a", progress=True)
t = result.times
w = result.weights  # (T, n)
wmh = result.w_minus_h
low = int(np.argmin(result.summary["final"]["h"]))  # the paper's robot 2 (index 1)
print(f"robot {low + 1} has h = {result.summary['final']['h'][low]}; final weights {np.round(w[-1], 2)}")

# %% The figure.
fig, (ax_cost, ax_w, ax_wmh) = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
ax_cost.plot(t, result.metrics["cost_W"], color="black")
ax_cost.set(xlabel="time (s)", ylabel="W (eq. 4)", title="Global sensing cost")
for ax, values, label in ((ax_w, w, "$w_i$"), (ax_wmh, wmh, "$w_i - h_i$")):
    for i in range(result.n):
        if i != low:
            ax.plot(t, values[:, i], color="tab:blue", lw=1, label="other robots" if i == (1 if low == 0 else 0) else None)
    ax.plot(t, values[:, low], color="tab:green", lw=2, label=f"robot {low + 1}")
    ax.set(xlabel="time (s)", ylabel=label)
    ax.legend(loc="best", frameon=False)
ax_w.set_title("Trust weights")
ax_wmh.set_title("Consensus on $w - h$")

# %% Save.
out = sys.argv[1] if len(sys.argv) > 1 else "fig5.png"
fig.savefig(out, dpi=120)
print(f"wrote {out}")
