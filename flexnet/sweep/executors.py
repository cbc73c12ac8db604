"""Where sweep points run: every back end is a :class:`concurrent.futures.Executor`.

``serial`` runs each point in this process as it is submitted, ``processes``
is a :class:`~concurrent.futures.ProcessPoolExecutor`, ``dask`` the
``concurrent.futures`` face of a ``distributed.Client`` (an existing
scheduler, or a local cluster on loopback).  The sweep loop is the same for
all of them, so results cannot depend on the back end.
"""
from __future__ import annotations

import contextlib
import multiprocessing
import os
import threading
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from ..errors import UsageError

EXECUTORS = ("auto", "serial", "processes", "dask")
AUTO_PARALLEL_POINTS = 8      # from this many points up, "auto" uses processes


class SerialExecutor(Executor):
    """Runs each call at ``submit`` time, in this process (no pickling)."""

    def submit(self, fn, /, *args, **kwargs):
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as exc:  # noqa: BLE001 - delivered through the future, as a pool would
            future.set_exception(exc)
        return future


def cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def choose(executor: str, workers: int | None, n_points: int) -> str:
    """Resolve ``"auto"``: processes for many points on several cores, else serial."""
    if executor not in EXECUTORS:
        raise UsageError(f"unknown executor '{executor}' ({', '.join(EXECUTORS)})")
    if executor != "auto":
        return executor
    n = workers or cpu_count()
    return "processes" if n > 1 and n_points >= AUTO_PARALLEL_POINTS else "serial"


def _start_method():
    """fork when this process has no other thread (workers start in milliseconds);
    forkserver otherwise, since forking a threaded process can copy a held lock
    (measured: forkserver and spawn start 2 workers in about 3.5 s, fork in 0.05 s)."""
    if os.name != "posix":
        return "spawn"
    return "fork" if threading.active_count() == 1 else "forkserver"


@contextlib.contextmanager
def open_executor(kind: str, workers: int | None = None, scheduler: str | None = None):
    """Yield ``(executor, n_workers)`` for a resolved kind; shut it down on exit.

    Parameters
    ----------
    kind : {"serial", "processes", "dask"}
    workers : int, optional
        Processes (default: the usable cores); for a local Dask cluster, its workers.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``).
    """
    if scheduler is not None and kind != "dask":
        raise UsageError("--scheduler is for --executor dask")
    if kind == "serial":
        yield SerialExecutor(), 1
    elif kind == "processes":
        n = workers or cpu_count()
        ctx = multiprocessing.get_context(_start_method())
        pool = ProcessPoolExecutor(max_workers=n, mp_context=ctx)
        try:
            yield pool, n
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
    elif kind == "dask":
        with _dask(workers, scheduler) as pair:
            yield pair
    else:
        raise UsageError(f"unknown executor '{kind}'")


@contextlib.contextmanager
def _dask(workers, scheduler):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError("--executor dask needs Dask: pip install 'flexnet[dask]' "
                         "(dask[distributed])") from None
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers or cpu_count(), threads_per_worker=1,
                               processes=True, host="127.0.0.1", dashboard_address=None)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise UsageError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    try:
        n = max(1, sum(w.get("nthreads", 1) for w in
                       client.scheduler_info().get("workers", {}).values()))
        yield client.get_executor(), n
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
