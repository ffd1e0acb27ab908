"""tippetop.atlas on a Dask cluster, unchanged: the same sweep through joblib's dask backend on a
distributed.LocalCluster with two worker processes gives bit-identical results to the sweep in this
process, and the runs really are made by the workers. The cluster lives on this machine (127.0.0.1)."""

from __future__ import annotations

import logging
import os

import joblib
import numpy as np
import pytest

from tippetop import TippeTop
from tippetop.atlas import FIELDS, STATUS, sweep

distributed = pytest.importorskip("distributed")

EX1 = TippeTop.example1()
F = {n: i for i, n in enumerate(FIELDS)}
# 8 short runs (t_max 6 s): spins from non-inverting to inverting, two frictions
MUS = np.array([0.2, 0.3])[:, None]
OMEGAS = np.array([60.0, 120.0, 155.0, 250.0])[None, :]
RUN_KW = {"t_max": 6.0}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                       host="127.0.0.1", silence_logs=logging.ERROR)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def in_process():
    return sweep(EX1, MUS, OMEGAS, n_jobs=1, progress=False, **RUN_KW)


def test_in_process_sweep_is_not_trivial(in_process):
    """The grid mixes outcomes, so agreement below is agreement on different kinds of runs."""
    statuses = {int(s) for s in in_process[..., F["status"]].ravel()}
    assert len(statuses) >= 2, [STATUS[s] for s in statuses]
    assert np.isnan(in_process).any() and np.isfinite(in_process).any()


def test_dask_sweep_is_bit_identical(client, in_process):
    with distributed.get_task_stream(client) as stream, joblib.parallel_config(backend="dask"):
        on_cluster = sweep(EX1, MUS, OMEGAS, progress=False, **RUN_KW)
    assert on_cluster.shape == in_process.shape == (2, 4, len(FIELDS))
    assert on_cluster.tobytes() == in_process.tobytes()  # every bit, NaNs included
    workers = set(client.scheduler_info()["workers"])
    ran_on = {task["worker"] for task in stream.data}
    assert stream.data and ran_on <= workers, (ran_on, workers)


def test_workers_are_other_processes(client):
    pids = client.run(os.getpid)
    assert len(pids) == 2 and os.getpid() not in pids.values()


def test_dask_backend_sees_two_workers(client):
    with joblib.parallel_config(backend="dask"):
        assert joblib.Parallel(n_jobs=-1)._effective_n_jobs() == 2
