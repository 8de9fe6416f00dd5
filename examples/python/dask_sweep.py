"""A sweep of trustcov runs (seeds x laws) on Dask, gathered into one
DataFrame.

    python examples/python/dask_sweep.py                      # a LocalCluster here
    python examples/python/dask_sweep.py tcp://scheduler:8786 # an existing cluster

The spec is a plain dict (or a TOML file with the same keys, read with
`trustcov.sweep.load_spec`): the scenario (a built-in name, a path or a
table), the laws, the seeds and overrides (`t_end`, `dt`). Each task runs one
(seed, law) on a worker and returns one flat row; the rows come back in spec
order. On a real cluster only the `Client` line changes (the workers need
`trustcov` installed).
"""

import sys

from dask.distributed import Client, LocalCluster

from trustcov import sweep

SPEC = {
    "scenario": "paper-a",
    "laws": ["point", "boundary", "fixed", "oracle"],
    "seeds": [1, 2, 3, 4, 5, 6, 7, 8],
    "overrides": {"t_end": 50.0},
}


def main() -> None:
    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
        cluster = None
    else:
        # Scheduler and workers on this machine only, no dashboard.
        cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                               host="127.0.0.1", dashboard_address=None)
        client = Client(cluster)
    try:
        df = sweep.run_sweep(SPEC, client)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    cols = ["seed", "law", "sensing_cost_final", "cost_W_final", "w_minus_h_spread_final", "w_minus_h_min"]
    print(df[cols].to_string(index=False))
    print()
    print(df.groupby("law")[["sensing_cost_final", "cost_W_final"]].mean().to_string())


if __name__ == "__main__":
    main()
