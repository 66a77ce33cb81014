"""Dask clusters for sweeps: a LocalCluster of single-threaded worker processes, or an existing cluster.

Each worker is one process with one thread, so it owns one renderer (the render package caches it per
process) and one core. The worker environment is set before the worker imports anything (Nanny `env`),
so OpenGL picks EGL; on an existing cluster the `WorkerSetup` plugin sets it, which works as long as
nothing imported OpenGL in that worker yet (start remote workers with PYOPENGL_PLATFORM=egl to be sure).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Callable
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from ssa_sim.errors import InputError

log = logging.getLogger(__name__)

# One core per worker: no hidden thread pools inside a worker (numpy BLAS, OpenMP, Mesa llvmpipe).
WORKER_ENV = {
    "PYOPENGL_PLATFORM": os.environ.get("PYOPENGL_PLATFORM", "egl"),
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "LP_NUM_THREADS": "1",
}

# A task whose worker died this many times is given up (recorded as failed); the scheduler retries before.
ALLOWED_FAILURES = 3


def _drop_cancel_notices(record: logging.LogRecord) -> bool:
    """False for the worker's 'Async instruction ... ended with CancelledError' warning: a cancelled run
    is the sweep's own business (manifest.json says which), not a problem to print."""
    return "ended with CancelledError" not in record.getMessage()


def _worker_setup(warm: Callable[[], None] | None) -> None:
    """Runs once in every worker process (plugin setup): environment, log filter, optional warm-up."""
    for k, v in WORKER_ENV.items():
        os.environ.setdefault(k, v)
    state_log = logging.getLogger("distributed.worker.state_machine")
    if _drop_cancel_notices not in state_log.filters:
        state_log.addFilter(_drop_cancel_notices)
    if warm is not None:
        warm()


class WorkerSetup(WorkerPlugin):
    """Prepares each worker once (also workers that join or restart later): environment, warm-up.

    `warm` is a top-level function (pickled by reference) called with no argument, e.g. one that imports
    the simulator and builds the per-process renderer, so the first run is not slower than the others.
    """

    name = "ssa-sim-worker-setup"

    def __init__(self, warm: Callable[[], None] | None = None):
        self.warm = warm

    def setup(self, worker: Any) -> None:
        _worker_setup(self.warm)


def start_local(n_workers: int, *, allowed_failures: int = ALLOWED_FAILURES):
    """(cluster, client) of a LocalCluster with `n_workers` single-threaded worker processes."""
    import dask
    from distributed import Client, LocalCluster

    if n_workers < 1:
        raise InputError("--workers", None, f"need at least one worker (got {n_workers})")
    # worker-saturation 1.0: a worker holds only the run it executes, none queued behind it, so a run that
    # kills its worker cannot take healthy runs down with it (each death counts against every run the
    # worker holds; with the default 1.1 a single-threaded worker holds two).
    settings = {"distributed.scheduler.allowed-failures": allowed_failures,
                "distributed.scheduler.worker-saturation": 1.0}  # fmt: skip
    with dask.config.set(settings):
        cluster = LocalCluster(
            n_workers=n_workers,
            threads_per_worker=1,
            processes=True,
            env=dict(WORKER_ENV),
            dashboard_address=":0",  # any free port: its HTTP server always starts; never clash on 8787
            memory_limit=0,  # runs are small; a nanny killing a worker at a guessed limit helps no one
        )
    client = Client(cluster, set_as_default=False)
    log.info("local Dask cluster with %d workers at %s", n_workers, cluster.scheduler_address)
    return cluster, client


def check_address(address: str) -> None:
    """Raise InputError unless `address` looks like a Dask scheduler address (tcp://HOST:PORT)."""
    from distributed.comm.addressing import parse_address, parse_host_port
    from distributed.comm.registry import backends

    try:
        scheme, loc = parse_address(address, strict=True)
        if scheme not in backends:
            raise ValueError(f"unknown protocol {scheme!r} (known: {', '.join(sorted(backends))})")
        if scheme != "inproc":
            host, port = parse_host_port(loc)
            if not host or not port:
                raise ValueError("expected HOST:PORT")
    except ValueError as exc:
        raise InputError("--scheduler", None, f"bad scheduler address {address!r}: {exc}") from None


def connect(address: str, timeout_s: float = 10.0):
    """A Client of the existing cluster at `address`; InputError when malformed or unreachable."""
    from distributed import Client

    check_address(address)
    try:
        client = Client(address, timeout=f"{timeout_s}s", set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise InputError(
            "--scheduler", None, f"cannot reach a Dask scheduler at {address} within {timeout_s:g} s ({exc})"
        ) from None
    n = len(client.scheduler_info().get("workers", {}))
    if n == 0:
        log.warning("the cluster at %s has no workers yet: runs wait until workers join", address)
    log.info("connected to %s (%d workers)", address, n)
    return client


def worker_count(client) -> int:
    return len(client.scheduler_info().get("workers", {}))


def stop_local_workers(cluster, timeout_s: float = 1.0) -> None:
    """Kill a LocalCluster's worker processes now, runs in progress or not (an interrupted sweep does not
    wait for them, and a worker shut down gracefully logs its broken connections). Each nanny is first
    marked as closing, so it closes instead of restarting its worker. The killed runs' temporary
    folders are the caller's to remove."""
    import asyncio
    import signal

    from distributed.core import Status

    nannies = list(getattr(cluster, "workers", {}).values())

    async def kill_all() -> None:
        for n in nannies:
            pid = getattr(getattr(n, "process", None), "pid", None)
            n.status = Status.closing_gracefully  # on the worker's exit: close, do not restart
            if pid:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(pid, signal.SIGKILL)
        await asyncio.gather(*(n.close(timeout=timeout_s, reason="sweep-interrupted") for n in nannies),
                             return_exceptions=True)  # fmt: skip

    if nannies:
        cluster.sync(kill_all, callback_timeout=2 * timeout_s + 1)
