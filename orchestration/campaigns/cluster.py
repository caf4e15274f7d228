"""The Dask cluster a campaign runs on: a LocalCluster of single-thread worker processes, or an
existing scheduler (``dask scheduler`` / ``dask worker`` on other machines)."""

from __future__ import annotations

import logging
import os
from contextlib import contextmanager

import dask
from distributed import Client, LocalCluster

from orchestration.errors import ScenarioError

CONNECT_TIMEOUT = 10.0
"""Seconds to reach a ``--scheduler`` before the address counts as unreachable."""

WORKER_TIMEOUT = 120.0
"""Seconds to wait for a ``--scheduler``'s first worker."""

LOCAL_CONFIG = {"distributed.worker.profile.enabled": False,
                "distributed.admin.system-monitor.gil.enabled": False}
"""Dask settings of a LocalCluster's workers: no statistical profiler (it samples the worker
thread's stack every 10 ms) and no GIL monitor, whose cost comes out of single-threaded,
CPU-bound flights (``docs/campaigns.md``, "Throughput"); the dashboard keeps its task stream
and progress. Workers started by ``dask worker`` take their own settings
(``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False``)."""


def default_workers() -> int:
    """One worker per core this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


@contextmanager
def campaign_client(workers: int | None, scheduler: str | None):
    """A connected ``distributed.Client``; ScenarioError (bad input) for an unreachable
    scheduler. A LocalCluster's workers have one thread each (a flight is single-threaded,
    and the FMUs' Python must not share an interpreter between flights at once); its
    dashboard takes a free port."""
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise ScenarioError(f"--scheduler {scheduler}: cannot reach the scheduler: "
                                f"{type(exc).__name__}: {exc}") from None
        try:
            try:
                client.wait_for_workers(1, timeout=WORKER_TIMEOUT)
            except TimeoutError:
                raise ScenarioError(f"--scheduler {scheduler}: no worker joined in "
                                    f"{WORKER_TIMEOUT:g} s") from None
            yield client
        finally:
            client.close()
        return
    with dask.config.set(LOCAL_CONFIG):  # the nannies hand the workers this configuration
        cluster = LocalCluster(n_workers=workers or default_workers(), threads_per_worker=1,
                               processes=True, dashboard_address=":0",
                               silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()
