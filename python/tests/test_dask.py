"""A sweep of 10⁷ points with Dask on a LocalCluster of two worker
processes, map_blocks over dtcheck.dt, equal bit for bit to the same sweep
in this process (the README's Dask example, as a test)."""

import numpy as np
import dask.array as da
from distributed import Client, LocalCluster, futures_of, wait

import dtcheck

N = 10_000_000
CHUNK = 1_250_000


def inputs(index):
    """H and η from the point's index with exact float64 operations, so
    that every process and every chunking gives the same bits."""
    H = 1e-6 + (index % 10007) * 1e-7
    eta = 1e-5 * (1 + index % 101)
    return H, eta


def test_a_dask_sweep_on_two_processes_is_the_single_process_sweep_bit_for_bit():
    H, eta = inputs(np.arange(N, dtype=np.float64))
    want = {arith: dtcheck.dt(0.5, 0.5, 4.0, H, 0.0728, 2.0, eta, 998.2, arith=arith)
            for arith in ("f64", "correct")}
    del H, eta
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        dH, deta = inputs(da.arange(N, chunks=CHUNK, dtype=np.float64))
        for arith, expected in want.items():
            swept = da.map_blocks(
                dtcheck.dt, 0.5, 0.5, 4.0, dH, 0.0728, 2.0, deta, 998.2,
                arith=arith, dtype=np.float64,
            )
            got = swept.compute()
            assert got.shape == (N,)
            assert np.array_equal(got.view(np.uint64), expected.view(np.uint64)), arith
        # Both worker processes took part.
        persisted = swept.persist()
        wait(persisted)
        holders = client.who_has(futures_of(persisted))
        workers = {w for ws in holders.values() for w in ws}
        assert len(workers) == 2, workers
