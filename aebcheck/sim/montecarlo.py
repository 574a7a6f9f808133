"""The Monte Carlo driver: chunks of runs on any ``concurrent.futures.Executor``.

Run ``i`` depends only on ``(model, seed, i)`` (see :mod:`aebcheck.sim.draws`), and
:meth:`Batch.concat` orders rows by run index, so a batch is bit-identical
whatever the executor, the number of workers or the chunking. Chunks are handed
out lazily, at most a window of them in flight (:data:`WINDOW_PER_WORKER`), so
that neither memory nor the wait for Ctrl-C grows with the number of runs.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import signal
import time
from collections.abc import Callable, Iterator
from multiprocessing.connection import wait as wait_for_sentinels
from multiprocessing.process import BaseProcess

import numpy as np

from aebcheck.errors import Interruption
from aebcheck.limits import available_cores
from aebcheck.model import types as t
from aebcheck.sim import batch, draws, interrupt
from aebcheck.sim.engine import Engine
from aebcheck.sim.plan import Plan
from aebcheck.sim.run import PhaseMap, plan_for, run_row
from aebcheck.sim.trace import NEVER, Batch

#: ``progress(completed_runs)``, called in this process as chunks finish
Progress = Callable[[int], object]


class Interrupted(Interruption):
    """Raised by :func:`simulate` on Ctrl-C once the workers are stopped.

    ``partial`` holds the runs that completed (whole chunks, ordered by run index;
    not necessarily a prefix of the run indices); ``completed`` is their number.
    ``forced``: a second Ctrl-C stopped the workers at once, and no runs were kept."""

    def __init__(self, partial: Batch, completed: int, forced: bool = False):
        super().__init__(f"interrupted after {completed} completed runs")
        self.partial = partial
        self.completed = completed
        self.forced = forced


def simulate_chunk(model: t.Model, seed: int, start: int, stop: int, *, fast: bool = True) -> Batch:
    """Runs ``start`` .. ``stop - 1`` as a :class:`Batch` (picklable, for any executor):
    by the batch path (:mod:`aebcheck.sim.batch`) where it supports the model, else, or
    with ``fast=False``, run by run by the engine; the numbers are the same."""
    return chunk_batch(model, seed, start, stop, fast=fast)


def chunk_batch(
    model: t.Model,
    seed: int,
    start: int,
    stop: int,
    stream: Callable[[int], Callable[..., draws.Stream]] | None = None,
    phases_from: Callable[[int], PhaseMap] | None = None,
    execution: Callable[[int], Callable[[Engine], None]] | None = None,
    *,
    fast: bool = True,
) -> Batch:
    """:func:`simulate_chunk`; ``stream(k)``, ``phases_from(k)`` and ``execution(k)`` give run
    ``start + k``'s stream factory, phase map and execution-time hook
    (:func:`aebcheck.sim.run.run_row`), for importance sampling (:mod:`aebcheck.sim.rare`):
    biased runs are always the engine's (the batch path draws nominally)."""
    biased = stream is not None or phases_from is not None or execution is not None
    plan = plan_for(model)
    columns = batch.simulate_columns(plan, seed, start, stop) if fast and not biased else None
    v0, times, speed, gap, events = columns or engine_columns(plan, seed, start, stop, stream, phases_from, execution)
    n, c = len(v0), plan.columns
    # white-box columns, plus one that never occurs for steps without a realization (source -1)
    src = np.array(plan.step_source, dtype=np.intp)

    def column(white: np.ndarray, missing: float) -> np.ndarray:
        return np.concatenate([white.reshape(n, c), np.full((n, 1), missing, dtype=white.dtype)], axis=1)[:, src]

    return Batch(
        plan.step_ids,
        np.arange(start, stop, dtype=np.int64),
        v0,
        column(times, NEVER),
        column(speed, np.nan),
        column(gap, np.nan),
        events,
    )


def engine_columns(
    plan: Plan,
    seed: int,
    start: int,
    stop: int,
    stream: Callable[[int], Callable[..., draws.Stream]] | None = None,
    phases_from: Callable[[int], PhaseMap] | None = None,
    execution: Callable[[int], Callable[[Engine], None]] | None = None,
) -> batch.Columns:
    """Runs ``start`` .. ``stop - 1`` by the engine, one after another, as white-box columns
    (``stream``, ``phases_from``, ``execution``: :func:`chunk_batch`)."""
    phases, heads = draws.prefetch(seed, start, stop, len(plan.random_phases), dict(plan.uniform_heads))
    rows = [
        run_row(
            plan,
            seed,
            i,
            True,
            (None if phases is None else phases[k], {f: h[k] for f, h in heads.items()}),
            expand=False,
            stream=draws.Stream if stream is None else stream(k),
            phases_from=None if phases_from is None else phases_from(k),
            execution=None if execution is None else execution(k),
        )
        for k, i in enumerate(range(start, stop))
    ]
    n, c = len(rows), plan.columns

    def column(k: int, dtype: type[np.generic]) -> np.ndarray:
        return np.array([r[k] for r in rows], dtype=dtype).reshape(n, c)

    return (
        np.array([r[0] for r in rows], dtype=np.float64),
        column(1, np.int64),
        column(2, np.float64),
        column(3, np.float64),
        np.array([r[4] for r in rows], dtype=np.int64),
    )


def empty_batch(model: t.Model) -> Batch:
    return simulate_chunk(model, 0, 0, 0)


def ignore_sigint() -> None:
    """Worker initializer: Ctrl-C goes to the main process only, which stops the workers;
    SIGTERM back to its default, so that :func:`terminate_pool` (and anyone else) can
    stop a worker with it (a forked worker inherits the main process's deferring handler)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def default_chunk_size(runs: int, jobs: int) -> int:
    """About 8 chunks per worker (progress and load balance), 100..5000 runs each."""
    return max(1, min(5000, max(100, -(-runs // (8 * max(jobs, 1))))))


def chunk_bounds(runs: int, start: int, jobs: int, chunk_size: int | None) -> Iterator[tuple[int, int]]:
    """``(a, b), ...``: runs ``start .. start + runs - 1`` in chunks (the last may be
    shorter), made as they are taken, so that 10^12 runs cost no memory here."""
    if runs < 0 or start < 0:
        raise ValueError("runs and start must be >= 0")
    size = chunk_size or default_chunk_size(runs, jobs)
    stop = start + runs
    return ((a, min(a + size, stop)) for a in range(start, stop, size))


#: chunks in flight (handed to the executor, not yet collected) per worker: each worker
#: has a chunk queued behind the one it runs while results come back, and a sweep's
#: batch queued ahead adds its own window; memory does not grow with the runs
WINDOW_PER_WORKER = 4


def workers(executor: cf.Executor, jobs: int | None) -> int:
    """The workers to keep busy: ``jobs`` if given, else the executor's own number
    (``max_workers`` of a Dask executor, ``_max_workers`` of the ``concurrent.futures``
    pools), else the available cores."""
    n = jobs or getattr(executor, "max_workers", None) or getattr(executor, "_max_workers", None)
    return n if isinstance(n, int) and n > 0 else available_cores()


class PendingBatch:
    """The chunks of one batch on an executor (:func:`submit_batch`): at most
    ``window`` in flight, the next handed out as one is collected. :meth:`collect`
    waits for them. Its first window is queued at once, which lets a caller keep
    the workers busy with the next batch while it judges this one."""

    def __init__(
        self,
        model: t.Model,
        submit: Callable[[int, int], cf.Future[Batch]],
        bounds: Iterator[tuple[int, int]],
        window: int,
    ):
        self.model = model
        self._submit = submit  # (start, stop) -> the chunk's future
        self._bounds = bounds
        self.window = max(1, window)
        self.futures: list[cf.Future[Batch]] = []  # in flight, in submission order

    def fill(self) -> None:
        """Hand out chunks until ``window`` are in flight or none is left; a Ctrl-C
        request stops it before the next one (:func:`interrupt.checkpoint`)."""
        while len(self.futures) < self.window:
            interrupt.checkpoint()
            bound = next(self._bounds, None)
            if bound is None:
                return
            self.futures.append(self._submit(*bound))

    def collect(self, progress: Progress | None = None) -> Batch:
        """The batch, once every chunk is in; ``progress(completed_runs)`` as they come
        (in submission order among those that complete together). Ctrl-C or a
        KeyboardInterrupt from ``progress``: the chunks in flight are cancelled, no
        more are handed out, and :class:`Interrupted` carries the completed runs."""
        gathered = _Gathered(self.model, progress)
        try:
            with interrupt.deferred_sigint():
                self.fill()
                while self.futures:
                    interrupt.checkpoint()
                    ready, _ = cf.wait(self.futures, timeout=POLL_S, return_when=cf.FIRST_COMPLETED)
                    done = [fut for fut in self.futures if fut in ready]
                    self.futures = [fut for fut in self.futures if fut not in ready]
                    for fut in done:
                        gathered.add(fut.result())
                    self.fill()
        except KeyboardInterrupt:
            self.cancel()
            raise gathered.interrupted() from None
        except BaseException:  # a chunk failed: do not leave the rest running
            self.cancel()
            raise
        return gathered.batch()

    def cancel(self) -> None:
        """Hand out no more chunks; cancel those in flight not yet started (started
        ones finish, unread)."""
        self._bounds = iter(())
        for fut in self.futures:
            fut.cancel()


def submit_batch(
    model: t.Model,
    runs: int,
    seed: int,
    executor: cf.Executor,
    *,
    start: int = 0,
    jobs: int | None = None,
    chunk_size: int | None = None,
    window: int | None = None,
) -> PendingBatch:
    """Hand runs ``start .. start + runs - 1`` to ``executor`` in chunks, without waiting:
    the first ``window`` chunks now (default :data:`WINDOW_PER_WORKER` per worker, see
    :func:`workers`), the others as :meth:`PendingBatch.collect` takes results in."""
    n = workers(executor, jobs)
    bounds = chunk_bounds(runs, start, n, chunk_size)
    # the workers need neither the document snapshot nor its origins (10 KB a chunk, not 33 KB)
    work = dataclasses.replace(model, document={}, origins={})

    def submit(a: int, b: int) -> cf.Future[Batch]:
        return executor.submit(simulate_chunk, work, seed, a, b)

    pending = PendingBatch(model, submit, bounds, window or WINDOW_PER_WORKER * n)
    try:
        pending.fill()
    except BaseException:
        pending.cancel()
        raise
    return pending


class _Gathered:
    """The batches of completed chunks, their number of runs, and the progress report."""

    def __init__(self, model: t.Model, progress: Progress | None = None):
        self.model, self.progress = model, progress
        self.batches: list[Batch] = []
        self.runs = 0

    def add(self, batch: Batch) -> None:
        self.batches.append(batch)
        self.runs += batch.runs
        if self.progress is not None:
            self.progress(self.runs)

    def batch(self) -> Batch:
        return Batch.concat(self.batches) if self.batches else empty_batch(self.model)

    def interrupted(self) -> Interrupted:
        return Interrupted(self.batch(), self.runs)


def simulate(
    model: t.Model,
    runs: int,
    seed: int,
    *,
    start: int = 0,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    progress: Progress | None = None,
) -> Batch:
    """Simulate runs ``start .. start + runs - 1`` (each as in any other batch, so
    batches of adjacent ranges concatenate to the batch of their union).

    ``executor``: any ``concurrent.futures.Executor``; None: a process pool of
    ``jobs`` workers (default: the available cores), or inline when ``jobs == 1``.
    ``progress(completed_runs)`` is called in this process as chunks finish.

    Ctrl-C (see :mod:`aebcheck.sim.interrupt`) or a KeyboardInterrupt raised by
    ``progress`` stops it: pending chunks are cancelled, an own pool finishes
    the chunks its workers hold and shuts down (a second Ctrl-C terminates the
    workers at once), and :class:`Interrupted` carries the completed runs.
    """
    jobs = jobs or (None if executor is not None else available_cores())
    with interrupt.deferred_sigint():
        if executor is None and jobs == 1:
            gathered = _Gathered(model, progress)
            try:
                for a, b in chunk_bounds(runs, start, 1, chunk_size):
                    interrupt.checkpoint()
                    gathered.add(simulate_chunk(model, seed, a, b))
            except KeyboardInterrupt:
                raise gathered.interrupted() from None
            return gathered.batch()

        pool: cf.Executor
        own: cf.ProcessPoolExecutor | None = None  # a pool of our own, shut down here
        if executor is None:
            pool = own = cf.ProcessPoolExecutor(max_workers=jobs, initializer=ignore_sigint)
        else:
            pool = executor
        try:
            try:
                pending = submit_batch(model, runs, seed, pool, start=start, jobs=jobs, chunk_size=chunk_size)
            except KeyboardInterrupt:  # the first Ctrl-C, while the first chunks were handed out
                raise Interrupted(empty_batch(model), 0) from None
            return pending.collect(progress)
        except Interrupted:
            if own is not None:
                shutdown_pool(own)
            raise
        except KeyboardInterrupt:  # a second Ctrl-C while the first was being handled: stop at once
            if own is not None:
                terminate_pool(own)
            raise Interrupted(empty_batch(model), 0, forced=True) from None
        finally:
            if own is not None:
                own.shutdown(wait=True, cancel_futures=True)


#: seconds between looks at the Ctrl-C request while waiting for chunks
POLL_S = 0.05


def shutdown_pool(pool: cf.Executor) -> None:
    """Shut ``pool`` down after Ctrl-C: cancel what is queued and let the workers
    finish the chunks they hold (the supported path, which cannot leave the pool's
    threads blocked). A second Ctrl-C meanwhile terminates a local pool's workers
    at once; for another executor it propagates."""
    try:
        pool.shutdown(wait=True, cancel_futures=True)
    except KeyboardInterrupt:
        if not isinstance(pool, cf.ProcessPoolExecutor):
            raise
        terminate_pool(pool)


#: seconds :func:`terminate_pool` waits at each stage (SIGTERM, SIGKILL, the pool's thread)
JOIN_S = 5.0


def terminate_pool(pool: cf.ProcessPoolExecutor) -> None:
    """Stop a process pool's workers now (they ignore SIGINT), without waiting for
    chunks; on return every worker has exited and been reaped.

    A worker killed while writing its result leaves a partial message in the
    result pipe, on which the pool's manager thread (and so interpreter exit)
    would block forever; closing this process's write end gives it EOF instead,
    which the pool handles as a broken pool. That thread then reaps the workers
    itself: a worker it has reaped but not yet marked looks alive to this thread
    (both call waitpid; the loser gets ECHILD), so the workers' exit is watched
    through their sentinels, and the thread is waited for before the join."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    results = getattr(pool, "_result_queue", None)  # shutdown() drops these references
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for stop in ("terminate", "kill"):  # SIGTERM, then SIGKILL for one that did not act on it in time
        running = _running(processes, 0)
        for proc in running:
            getattr(proc, stop)()
        if not _running(running, JOIN_S):
            break
    writer = getattr(results, "_writer", None)
    if writer is not None:
        writer.close()
    if manager is not None:
        manager.join(timeout=JOIN_S)
    for proc in processes:
        proc.join(timeout=JOIN_S)  # marks it exited; at once, since it has exited


def _running(processes: list[BaseProcess], timeout: float) -> list[BaseProcess]:
    """The processes that have not exited within ``timeout`` seconds (by their sentinels,
    which do not reap them)."""
    deadline = time.monotonic() + timeout
    left = list(processes)
    while left:
        exited = wait_for_sentinels([p.sentinel for p in left], max(0.0, deadline - time.monotonic()))
        left = [p for p in left if p.sentinel not in exited]
        if not exited or time.monotonic() >= deadline:
            break
    return left
