"""Sweeps of runs (seeds x laws), serial or on Dask.

A sweep spec is a plain dict (or a TOML file with the same keys)::

    scenario = "paper-a"            # a built-in name, a TOML path, or a table
    laws = ["point", "fixed"]       # default: the scenario's law
    seeds = [1, 2, 3]               # default: the scenario's seed
    [overrides]                     # optional: t_end, dt
    t_end = 20.0

``tasks(spec)`` expands it into one task per (seed, law); ``run_task`` runs
one and returns a flat row (the summary's scalars and final metrics);
``run_sweep(spec, client)`` maps the tasks over a ``dask.distributed.Client``
(or runs them in this process without one) and gathers one DataFrame, a row
per (seed, law) in spec order. The same code runs on a ``LocalCluster`` or on
a cluster of many machines: only the client changes.

(The CLI has no ``trustcov sweep`` yet; when it gets one, it should read this
same spec.)
"""

from __future__ import annotations

import os
import tomllib
from typing import Any, Dict, List, Mapping, Optional, Union

from ._run import as_scenario, run

Spec = Mapping[str, Any]

OVERRIDE_KEYS = ("t_end", "dt")


def load_spec(path: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """Reads a sweep spec from a TOML file."""
    with open(path, "rb") as f:
        return tomllib.load(f)


def tasks(spec: Spec) -> List[Dict[str, Any]]:
    """One task per (seed, law), seeds outer, laws inner: ``{"scenario",
    "law", "seed", "overrides"}`` with the scenario as TOML text (so that a
    task pickles small and runs anywhere)."""
    unknown = set(spec) - {"scenario", "laws", "seeds", "overrides"}
    if unknown:
        raise ValueError(f"sweep spec: unknown keys {sorted(unknown)} (allowed: scenario, laws, seeds, overrides)")
    if "scenario" not in spec:
        raise ValueError("sweep spec: `scenario` is missing")
    scenario = as_scenario(spec["scenario"])
    overrides = dict(spec.get("overrides", {}))
    bad = set(overrides) - set(OVERRIDE_KEYS)
    if bad:
        raise ValueError(f"sweep spec: unknown overrides {sorted(bad)} (allowed: {', '.join(OVERRIDE_KEYS)})")
    laws = list(spec.get("laws", [scenario.law]))
    seeds = [int(s) for s in spec.get("seeds", [scenario.seed])]
    text = scenario.to_toml()
    return [
        {"scenario": text, "law": law, "seed": seed, "overrides": overrides}
        for seed in seeds
        for law in laws
    ]


def run_task(task: Mapping[str, Any]) -> Dict[str, Any]:
    """Runs one task; returns a flat row: scenario, law, seed, n, steps, t,
    the summary's metrics, and the final ``w - h`` range."""
    from ._native import Scenario

    o = task.get("overrides", {})
    r = run(
        Scenario.from_toml(task["scenario"]),
        law=task["law"],
        seed=task["seed"],
        t_end=o.get("t_end"),
        dt=o.get("dt"),
        progress=False,
    )
    s = r.summary
    wmh = s["final"]["w_minus_h"]
    row: Dict[str, Any] = {
        "scenario": s["scenario"],
        "law": s["law"],
        "seed": int(task["seed"]),
        "n": s["n"],
        "steps": s["steps"],
        "t": s["final"]["t"],
    }
    row.update(s["metrics"])
    row["w_minus_h_min"] = min(wmh)
    row["w_minus_h_max"] = max(wmh)
    return row


def run_sweep(spec: Spec, client: Optional[Any] = None) -> Any:
    """Runs every task of ``spec`` (on ``client``, a
    ``dask.distributed.Client``, when given) and returns one pandas DataFrame,
    a row per (seed, law) in spec order."""
    import pandas as pd

    todo = tasks(spec)
    if client is None:
        rows = [run_task(t) for t in todo]
    else:
        futures = client.map(run_task, todo, pure=False)
        rows = client.gather(futures)
    return pd.DataFrame(rows)
