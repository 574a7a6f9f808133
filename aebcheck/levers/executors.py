"""Executors for many simulations: local processes or a Dask cluster, one interface.

Everything that runs many simulations hands chunks of runs to a
:class:`concurrent.futures.Executor` (``aebcheck.sim.simulate(..., executor=)``).
:func:`make_executor` gives local worker processes by default, or a
:class:`DaskExecutor` (optional extra ``aebcheck[dask]``).

Retries and run accounting. Dask reschedules the tasks of a lost worker by
itself (up to the scheduler's ``allowed-failures``); a chunk whose task raised
is resubmitted here up to ``retries`` times. Each chunk is one task whose result
is a Batch of runs ``start..stop``; a Future resolves once, with the result of
exactly one successful attempt, so a retried chunk cannot be counted twice.
The sweep additionally checks that each configuration's batch holds every run
index exactly once (:func:`aebcheck.levers.sweep.check_runs`).
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import threading
from collections.abc import Callable
from typing import Any

from aebcheck.errors import AebcheckError
from aebcheck.limits import available_cores

#: the Dask extra's import error, turned into this message for the user
DASK_MISSING = (
    "--executor dask needs the optional extra: pip install 'aebcheck[dask]' (or pip install 'dask[distributed]')"
)


class ExecutorError(AebcheckError, RuntimeError):
    """An executor that cannot be started (missing extra, unreachable scheduler)."""


class DaskExecutor(cf.Executor):
    """A :class:`concurrent.futures.Executor` backed by a ``dask.distributed.Client``.

    ``submit`` returns a standard :class:`concurrent.futures.Future`. Tasks are
    impure (``pure=False``): the same chunk submitted twice is computed twice,
    never silently merged with another submission. A task that raises is
    resubmitted up to ``retries`` times before its Future carries the error.
    ``shutdown`` closes the client, and the cluster when this executor started it.
    """

    def __init__(self, client: Any, *, cluster: Any = None, retries: int = 2):
        self._client = client
        self._cluster = cluster
        self._retries = retries
        self._lock = threading.Lock()
        self._shutdown = False
        #: submissions per Future: attempts beyond the first (for tests and logs)
        self.resubmissions = 0

    @property
    def client(self) -> Any:
        return self._client

    @property
    def max_workers(self) -> int | None:
        """Threads of the cluster's workers now (how many chunks run at once; workers
        may come and go), None when the scheduler does not say."""
        try:
            return sum(self._client.nthreads().values()) or None
        except (OSError, TimeoutError, AttributeError):
            return None

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> cf.Future:
        with self._lock:
            if self._shutdown:
                raise RuntimeError("cannot submit after shutdown")
        future: cf.Future = cf.Future()
        future.set_running_or_notify_cancel()
        self._attempt(future, fn, args, kwargs, self._retries)
        return future

    def _attempt(self, future: cf.Future, fn, args, kwargs, retries_left: int) -> None:
        task = self._client.submit(fn, *args, pure=False, **kwargs)

        def done(t: Any) -> None:
            try:
                result = t.result()
            except BaseException as exc:  # noqa: BLE001 - forwarded to the Future
                if retries_left > 0 and not self._shutdown:
                    with self._lock:
                        self.resubmissions += 1
                    self._attempt(future, fn, args, kwargs, retries_left - 1)
                elif not future.done():
                    future.set_exception(exc)
                return
            if not future.done():
                future.set_result(result)

        task.add_done_callback(done)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            if self._shutdown:
                return
            self._shutdown = True
        try:
            self._client.close()
        finally:
            if self._cluster is not None:
                self._cluster.close()


def dask_executor(
    scheduler: str | None = None, *, workers: int | None = None, retries: int = 2, timeout: float = 10.0
) -> DaskExecutor:
    """Connect to the Dask scheduler at ``scheduler`` (``tcp://host:8786``), or
    start a :class:`distributed.LocalCluster` on loopback with ``workers``
    single-threaded worker processes (default: the available cores). ``timeout``:
    seconds to wait for the scheduler."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ExecutorError(DASK_MISSING) from None
    if scheduler:
        try:
            client = Client(scheduler, timeout=timeout)
        except (OSError, TimeoutError) as exc:
            raise ExecutorError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
        return DaskExecutor(client, retries=retries)
    n = workers or available_cores()
    # loopback only: a sweep must not open ports to the network; no dashboard
    cluster = LocalCluster(
        host="127.0.0.1",
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    return DaskExecutor(Client(cluster), cluster=cluster, retries=retries)


def local_executor(jobs: int | None = None) -> cf.Executor:
    """Local worker processes (``jobs`` of them, default the available cores) that ignore
    Ctrl-C, like the simulation's own pool: the main process stops them."""
    from aebcheck.sim.montecarlo import ignore_sigint

    return cf.ProcessPoolExecutor(max_workers=jobs or available_cores(), initializer=ignore_sigint)


def make_executor(kind: str = "local", *, jobs: int | None = None, scheduler: str | None = None) -> cf.Executor:
    """The executor for ``--executor kind`` (``local`` or ``dask``)."""
    if kind == "local":
        if scheduler:
            raise ExecutorError("--scheduler needs --executor dask")
        return local_executor(jobs)
    if kind == "dask":
        return dask_executor(scheduler, workers=jobs)
    raise ExecutorError(f"unknown executor {kind!r}: use local or dask")
