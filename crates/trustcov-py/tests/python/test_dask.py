"""A sweep of seeds x laws on a real dask.distributed cluster (scheduler and
two worker processes on 127.0.0.1): one row per (seed, law), each equal to
the single run."""

import pytest

import trustcov
from trustcov import sweep

distributed = pytest.importorskip("dask.distributed")


def test_tasks_expand_seeds_times_laws():
    todo = sweep.tasks({"scenario": "paper-a", "laws": ["point", "fixed"], "seeds": [1, 2, 3], "overrides": {"t_end": 1.0}})
    assert [(t["seed"], t["law"]) for t in todo] == [(s, l) for s in (1, 2, 3) for l in ("point", "fixed")]
    with pytest.raises(ValueError, match="unknown keys"):
        sweep.tasks({"scenario": "paper-a", "lawz": []})


def test_sweep_on_local_cluster_equals_single_runs(tmp_path):
    spec = {"scenario": "paper-a", "laws": ["point", "fixed", "oracle"], "seeds": [1, 4], "overrides": {"t_end": 5.0}}
    with distributed.LocalCluster(
        n_workers=2,
        processes=True,
        threads_per_worker=1,
        host="127.0.0.1",
        dashboard_address=None,
        local_directory=str(tmp_path),
    ) as cluster, distributed.Client(cluster, timeout="60s") as client:
        df = sweep.run_sweep(spec, client)
        workers = client.run(lambda: __import__("os").getpid())
    assert len(workers) == 2
    assert len(df) == 6
    assert list(zip(df["seed"], df["law"])) == [(s, l) for s in (1, 4) for l in ("point", "fixed", "oracle")]
    for row in df.to_dict("records"):
        single = trustcov.run("paper-a", law=row["law"], seed=row["seed"], t_end=5.0, progress=False).summary
        for key, value in single["metrics"].items():
            assert row[key] == value, key
        assert row["w_minus_h_min"] == min(single["final"]["w_minus_h"])
    # Different seeds place the robots differently.
    a = df[(df.law == "point")]["cost_W_initial"].tolist()
    assert a[0] != a[1]
