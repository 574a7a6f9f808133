"""Cores and CAN buses in the engine (``docs/semantics.md``, section 6).

A model with resources runs on :class:`ResourceEngine`: the engine of section 1 plus
entries of kind ``RESOURCE`` whose payload is ``(handler, argument)``, handled by the
small resource classes here, SimPy-style (a release or a frame *puts* work into a
queue, a dispatch or an arbitration *gets* the next item): :class:`Core` (jobs of tasks
queued by priority, fixed-priority preemptive or non-preemptive) and :class:`Bus`
(frames arbitrated by identifier, non-preemptive transmission in worst-case frame time).

Priorities of entries at one instant ``t`` (the engine's order ``(t, priority, sequence)``):
``0`` values become visible (publications, deliveries, a runnable's completion, a frame's
end of transmission, a frame's signal update), ``1 + rank`` activations (a triggered
task's release through its first runnable), ``n + 1`` periodic task releases and frame
queueings, ``n + 2`` dispatch of a core and arbitration of a bus (``n`` functions): so a
scheduler decides once everything of the instant has arrived.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from heapq import heapify, heappop, heappush, heapreplace
from typing import Any

import numpy as np

from aebcheck.model import resources as res
from aebcheck.model import types as t
from aebcheck.sim import draws
from aebcheck.sim.engine import DELIVERY, PUBLICATION, RESOURCE, VISIBLE, Engine
from aebcheck.sim.resplan import FramePlan, ResourcePlan, RunnablePlan

#: stream purposes of a model with resources (docs/semantics.md, section 4)
RESOURCE_PHASES, LOAD_EXECUTION = 5, 6
#: execution times drawn at once per stream (the i-th job takes the i-th value)
BLOCK = 64


@dataclass
class Recorder:
    """What a run with resources records when asked (:mod:`aebcheck.sim.schedule`):
    per job ``(task, number, activation, start, finish or None, segments, preemptions)``,
    per runnable ``(task, number, runnable, start, end)``, per transmission
    ``(frame, queued, start, end)``; ``to_horizon``: the run goes on to the horizon
    after every observed step has been recorded."""

    to_horizon: bool = False
    jobs: list[tuple[int, int, int, int, int | None, tuple[tuple[int, int], ...], int]] = field(default_factory=list)
    runnables: list[tuple[int, int, int, int, int]] = field(default_factory=list)
    frames: list[tuple[int, int, int, int]] = field(default_factory=list)
    #: jobs not finished when the run ended: (task, number, activation, start or None)
    open_jobs: list[tuple[int, int, int, int | None]] = field(default_factory=list)


class Job:
    """One job of a task on its core (mutable while it runs)."""

    __slots__ = (
        "activation",
        "number",
        "order",
        "preemptions",
        "priority",
        "r",
        "remaining",
        "rstart",
        "segments",
        "snapshot",
        "start",
        "task",
    )

    def __init__(self, task: int, number: int, priority: int, activation: int, order: int) -> None:
        self.task, self.number, self.priority, self.activation, self.order = task, number, priority, activation, order
        self.r = 0  # the runnable it is at
        self.remaining = -1  # ns of core time its runnable still needs (-1: not started)
        self.start: int | None = None
        self.rstart = 0
        self.snapshot: list[Any] = []
        self.segments: list[tuple[int, int]] = []
        self.preemptions = 0


class Core:
    """A core: its ready queue (a heap by priority, then release order) and the job on it."""

    __slots__ = (
        "context_switch",
        "holding",
        "index",
        "last",
        "preemptive",
        "ready",
        "running",
        "since",
        "token",
        "waiting",
    )

    def __init__(self, index: int, preemptive: bool, context_switch: int) -> None:
        self.index, self.preemptive, self.context_switch = index, preemptive, context_switch
        self.ready: list[tuple[int, int, Job]] = []
        self.running: Job | None = None
        self.holding: Job | None = None  # non-preemptive: the job that goes on with its next runnable
        self.last: Job | None = None  # the job dispatched last (no switch to continue it)
        self.since = 0
        self.token = 0  # invalidates the completion entry of a preempted job
        self.waiting = -1  # instant of the dispatch entry already pushed (-1: none)

    def put(self, job: Job) -> None:
        heappush(self.ready, (-job.priority, job.order, job))


class Bus:
    """A CAN bus: its pending frames and the one on the wire.

    Interfering traffic (periodic frames that realise no link: nothing in the run reads
    them) is simulated lazily, in :meth:`advance`, only as far as the run needs the bus:
    when a frame that carries values is queued or arbitrated. Exact: the same queueings,
    arbitrations and transmissions as entries in the heap would give (the module
    docstring's order: at one instant the queueings, then the arbitration), since no
    carried frame is pending while the bus advances on its own."""

    __slots__ = (
        "carrying",
        "clock",
        "frames",
        "free_at",
        "index",
        "keys",
        "on_wire",
        "pending",
        "phases",
        "recorder",
        "skip",
        "waiting",
    )

    def __init__(self, index: int, frames: tuple[FramePlan, ...], recorder: Recorder | None) -> None:
        self.index, self.frames, self.recorder = index, frames, recorder
        self.keys = [f.key for f in frames]
        #: a bound on its busy periods: interfering traffic older than that is skipped
        #: (:meth:`advance`); None: never (a recorder keeps every transmission)
        self.skip: int | None = None
        self.phases: dict[int, int] = {}  # interfering frame -> its first queueing
        self.pending: dict[int, int] = {}  # frame -> instant it was queued
        self.on_wire = -1  # the interfering frame being transmitted (-1: none)
        self.free_at = 0  # its end of transmission
        self.carrying = False  # a frame with values is on the wire (its end is an entry)
        self.clock: list[tuple[int, int]] = []  # (next queueing, frame) of the interfering frames
        self.waiting = -1  # instant of the arbitration entry already pushed (-1: none)

    @property
    def idle(self) -> bool:
        return self.on_wire < 0 and not self.carrying

    def start(self, t_now: int, fi: int) -> int:
        """Frame ``fi`` wins arbitration at ``t_now``; returns its queueing instant."""
        queued = self.pending.pop(fi)
        if self.recorder is not None:  # its end is known now (a frame on the wire is never preempted)
            self.recorder.frames.append((fi, queued, t_now, t_now + self.frames[fi].duration))
        return queued

    def winner(self) -> int:
        frames = self.frames
        return min(self.pending, key=lambda k: frames[k].key)

    def advance(self, t_now: int) -> None:
        """The interfering traffic up to ``t_now``: every queueing and end of transmission
        at or before it, every arbitration before it (the one at ``t_now``, if any, is the
        caller's)."""
        clock, frames, pending = self.clock, self.frames, self.pending
        skip = self.skip
        stale = skip is not None and clock and clock[0][0] < t_now - skip and not self.carrying
        if stale and skip is not None and not any(frames[k].carries for k in pending):
            self._restart(t_now - skip)
            clock = self.clock
        keys = self.keys if self.recorder is None else None
        while True:
            nq = clock[0][0] if clock else t_now + 1
            wire = self.on_wire >= 0
            x = min(nq, self.free_at) if wire else nq
            if x > t_now:
                return
            if wire and x == self.free_at:
                self.on_wire = -1
            while clock and clock[0][0] == x:
                fi = clock[0][1]
                pending.setdefault(fi, x)
                heapreplace(clock, (x + frames[fi].period, fi))
            if x < t_now and self.on_wire < 0 and not self.carrying and pending:
                if keys is None:
                    fi = self.winner()
                    self.start(x, fi)
                else:  # the same, without the record
                    fi = min(pending, key=keys.__getitem__)
                    del pending[fi]
                self.on_wire, self.free_at = fi, x + frames[fi].duration

    def _restart(self, at: int) -> None:
        """Forget the interfering traffic before ``at`` and go on from an empty bus there.
        Exact for every instant from ``at + skip`` on: the busy period that contains such
        an instant began at or after ``at`` (no busy period is longer than ``skip``), when
        the bus was idle with nothing pending; from ``at`` on the restarted bus has a subset
        of the queued frames, so (work-conserving) it is idle then too, and from then on
        both have the same queueings. Only while no carried frame is pending or on the wire."""
        frames, phases = self.frames, self.phases
        self.pending.clear()
        self.on_wire = -1
        clock = []
        for fi, phase in phases.items():
            period = frames[fi].period
            clock.append((phase if at <= phase else phase - ((phase - at) // period) * period, fi))
        heapify(clock)
        self.clock = clock


class ResourceEngine(Engine):
    """The engine of a model with resources (module docstring)."""

    __slots__ = (
        "buses",
        "core_of",
        "cores",
        "exec_of",
        "exec_rngs",
        "frame_gap",
        "frame_last",
        "frame_queued",
        "n_jobs",
        "now",
        "order",
        "own_jobs",
        "recorder",
        "rel",
        "res",
        "run_phases",
        "signals",
        "uid",
    )

    def attach(self, seed: int, run_index: int, recorder: Recorder | None = None) -> None:
        """Set up the cores and buses of run ``run_index`` of ``seed`` (after construction,
        as :class:`Engine`; ``recorder`` receives the schedule)."""
        plan = self.plan
        assert plan.resources is not None
        rp: ResourcePlan = plan.resources
        self.res, self.recorder = rp, recorder
        self.cores = [Core(k, c.preemptive, c.context_switch) for k, c in enumerate(rp.cores)]
        self.buses = [Bus(k, rp.frames, recorder) for k in range(len(rp.buses))]
        self.n_jobs = [0] * len(rp.tasks)
        self.order = 0
        self.uid = 0  # the entry's f field of RESOURCE entries: a unique tiebreaker
        self.rel = len(plan.functions) + 1  # priority of releases and queueings; + 1: dispatch, arbitration
        self.now = 0  # the latest instant a core or bus acted at (how far the recorder's bus goes)
        self.signals: list[dict[int, Any]] = [{} for _ in rp.frames]  # per frame: carried function -> value
        self.frame_last = [-(2**62)] * len(rp.frames)  # last on-event queueing
        self.frame_gap = [False] * len(rp.frames)  # a queueing waits for the minimum gap
        self.frame_queued = [-(2**62)] * len(rp.frames)  # last queueing of a carried frame
        rngs: dict[tuple[int, int], np.random.Generator] = {}
        blocks: dict[tuple[int, int], tuple[list[int], int]] = {}
        self.exec_rngs = (blocks, rngs, seed, run_index)
        #: a runnable's execution time at its start (importance sampling replaces it: sim/rare.py)
        self.exec_of: Callable[[RunnablePlan, int], int] = self._execution
        words = (
            draws.bits(seed, run_index, RESOURCE_PHASES).random_raw(len(rp.random_phases)).tolist()
            if rp.random_phases
            else []
        )
        drawn = {
            (what, k): draws.phase_from_word(w, lo, hi)
            for (what, k, lo, hi), w in zip(rp.random_phases, words, strict=True)
        }
        self.run_phases = (
            [drawn.get(("task", k), _fixed(tk.phase)) for k, tk in enumerate(rp.tasks)],
            [drawn.get(("frame", k), _fixed(fr.phase)) for k, fr in enumerate(rp.frames)],
        )
        self.own_jobs: dict[int, Callable[[int], Any]] = {}

    # -- entries ---------------------------------------------------------------------
    def push(self, t_at: int, priority: int, handler: Callable[[int, Any], None], arg: Any) -> None:
        self.seq += 1
        self.uid += 1  # a sender's entry may share (t, priority, sequence) with another: never compare payloads
        heappush(self.heap, (t_at, priority, self.seq, RESOURCE, self.uid, (handler, arg)))

    def run(self, horizon_ns: int, max_events: int | None = None) -> None:
        """Set up the cores and buses, then the run of :class:`Engine`; a runnable's
        behavior is called by its core (at its completion), a sender's publication also
        updates the frames that carry it."""
        rp, behaviors = self.res, self.behaviors
        for f, b in enumerate(behaviors):
            if f in rp.scheduled:
                self.own_jobs[f] = b.job
                b.job = self._trigger(f) if f in rp.triggers else _idle
            elif f in rp.sends:
                b.job = self._sender(f, b.job)
        if self.recorder is not None and self.recorder.to_horizon:
            self.pending = 2**62  # never all recorded: on to the horizon
        self.seq = -(len(rp.tasks) + len(rp.frames)) - 1  # the first entries come before the engine's
        rel = self.rel
        task_phases, frame_phases = self.run_phases
        for k, tk in enumerate(rp.tasks):
            if tk.period:
                self.push(task_phases[k], rel, self._periodic, k)
        for k, fr in enumerate(rp.frames):
            if fr.period and fr.carries:  # carries values: its queueings are entries
                self.push(frame_phases[k], rel, self._cycle, k)
            elif fr.period:  # interfering traffic: queued by its bus as the run needs it
                heappush(self.buses[fr.bus].clock, (frame_phases[k], k))
                self.buses[fr.bus].phases[k] = frame_phases[k]
        if self.recorder is None:
            for bus, bound in zip(self.buses, rp.busy_bounds, strict=True):
                bus.skip = bound
        try:
            super().run(horizon_ns, max_events)
        finally:
            for b in behaviors:
                b.__dict__.pop("job", None)  # the class's job again
            self.own_jobs = {}
            if self.recorder is not None:
                self._open()

    def _open(self) -> None:
        rec = self.recorder
        assert rec is not None
        for bus in self.buses:  # the interfering traffic as far as the run went
            bus.advance(self.horizon if rec.to_horizon else self.now)
        for core in self.cores:
            jobs = [core.running, core.holding, *(j for _, _, j in core.ready)]
            for job in jobs:
                if job is not None:
                    rec.open_jobs.append((job.task, job.number, job.activation, job.start))

    # -- tasks -------------------------------------------------------------------------
    def _periodic(self, t_now: int, k: int) -> None:
        self._release(t_now, k)
        self.seq += 1
        self.uid += 1
        heappush(
            self.heap, (t_now + self.res.tasks[k].period, self.rel, self.seq, RESOURCE, self.uid, (self._periodic, k))
        )

    def _trigger(self, f: int) -> Callable[[int], None]:
        k = self.res.triggers[f]

        def release(t_now: int) -> None:
            self._release(t_now, k)

        return release

    def _release(self, t_now: int, k: int) -> None:
        self.now = t_now
        tk = self.res.tasks[k]
        self.order += 1
        job = Job(k, self.n_jobs[k], tk.priority, t_now, self.order)
        self.n_jobs[k] += 1
        core = self.cores[tk.core]
        core.put(job)
        run = core.running
        if run is None or (core.preemptive and tk.priority > run.priority):  # else the dispatch changes nothing
            self._wake_core(core, t_now)

    def _wake_core(self, core: Core, t_now: int) -> None:
        if core.waiting != t_now:
            core.waiting = t_now
            self.push(t_now, self.rel + 1, self._dispatch, core.index)

    def _dispatch(self, t_now: int, c: int) -> None:
        """The scheduler of core ``c`` at ``t_now``: the highest-priority ready job runs;
        a running job is preempted by a higher-priority one (preemptive cores only)."""
        core = self.cores[c]
        core.waiting = -1
        run = core.running
        if run is not None:
            if not core.preemptive or not core.ready or -core.ready[0][0] <= run.priority:
                return
            run.remaining -= t_now - core.since
            run.segments.append((core.since, t_now))
            run.preemptions += 1
            core.token += 1  # its completion entry no longer applies
            core.running = None
            core.put(run)
        if core.holding is not None:
            job, core.holding = core.holding, None
        elif core.ready:
            job = heappop(core.ready)[2]
        else:
            return
        if job.remaining < 0:
            self._start_runnable(job, t_now)
        if core.last is not job:
            job.remaining += core.context_switch
        core.last, core.running, core.since = job, job, t_now
        self.push(t_now + job.remaining, VISIBLE, self._complete, (c, core.token))

    def _start_runnable(self, job: Job, t_now: int) -> None:
        """The runnable's start: it reads its inputs now and its execution time is drawn."""
        rn = self.res.tasks[job.task].runnables[job.r]
        if job.start is None:
            job.start = t_now
        job.rstart = t_now
        if rn.function >= 0:
            job.snapshot = list(self.behaviors[rn.function].inputs)
        job.remaining = self.exec_of(rn, t_now)

    def _execution(self, rn: RunnablePlan, t_now: int) -> int:
        """The runnable's execution time for this job, starting at ``t_now`` (unused here:
        a biased draw's window depends on it): fixed, or the next value of its stream
        (docs/semantics.md, section 4), drawn :data:`BLOCK` at a time."""
        e = rn.execution
        if isinstance(e, t.Fixed):
            return e.value_ns
        key = (draws.EXECUTION, rn.function) if rn.function >= 0 else (LOAD_EXECUTION, rn.load)
        drawn = self.exec_rngs[0].get(key)
        if drawn is None or drawn[1] == BLOCK:
            drawn = self.exec_rngs[0][key] = (self._block(key, e), 0)
        values, k = drawn
        self.exec_rngs[0][key] = (values, k + 1)
        return values[k]

    def _block(self, key: tuple[int, int], e: res.ExecutionTime) -> list[int]:
        """The next :data:`BLOCK` execution times of stream ``key``: uniform integers on
        ``[min, max]`` (``Generator.integers(..., endpoint=True, size=BLOCK)``), or
        empirical values (:func:`draw_empirical` of ``Generator.random(BLOCK)``)."""
        rngs, seed, run_index = self.exec_rngs[1], self.exec_rngs[2], self.exec_rngs[3]
        rng = rngs.get(key)
        if rng is None:
            rng = rngs[key] = draws.stream(seed, run_index, *key)
        if isinstance(e, t.UniformTime):
            return [int(v) for v in rng.integers(e.min_ns, e.max_ns, endpoint=True, size=BLOCK)]
        assert isinstance(e, res.Empirical)
        return [draw_empirical(e, float(u)) for u in rng.random(BLOCK)]

    def _complete(self, t_now: int, arg: tuple[int, int]) -> None:
        """The running runnable of core ``c`` completes: its behavior runs and publishes;
        the job goes on with its next runnable or terminates."""
        c, token = arg
        core = self.cores[c]
        if token != core.token:
            return
        self.now = t_now
        job = core.running
        assert job is not None
        core.running = None
        job.segments.append((core.since, t_now))
        tk = self.res.tasks[job.task]
        rn = tk.runnables[job.r]
        rec = self.recorder
        if rec is not None:
            rec.runnables.append((job.task, job.number, job.r, job.rstart, t_now))
        if rn.function >= 0:
            self._behave(rn.function, job.rstart, t_now, job.snapshot)
        job.r += 1
        job.remaining, job.snapshot = -1, []
        if job.r == len(tk.runnables):
            if rec is not None:
                assert job.start is not None
                rec.jobs.append(
                    (job.task, job.number, job.activation, job.start, t_now, tuple(job.segments), job.preemptions)
                )
        elif core.preemptive:
            core.put(job)
        else:
            core.holding = job
        self._wake_core(core, t_now)

    def _behave(self, f: int, start: int, end: int, snapshot: list[Any]) -> None:
        """The job of scheduled function ``f`` that started at ``start``, with the inputs
        it read then, completing at ``end`` (its output instant)."""
        inputs = self.behaviors[f].inputs
        now = inputs[:]
        inputs[:] = snapshot
        self.job_f, self.job_t, self.job_out = f, start, end
        value = self.own_jobs[f](start)
        inputs[:] = now
        rp = self.res
        obs = rp.obs_activation[f]
        if obs is not None:  # _record keeps the first instant of each column
            self._record(obs, start, start)
        obs = rp.obs_output[f]
        if value is not None and obs is not None:
            self._record(obs, start, end)
        if self.log is not None:
            self.log.append((f, start, end, value is not None))
        if value is None:
            return
        if self.plan.fanout[f]:
            self.seq += 1
            heappush(self.heap, (end, VISIBLE, self.seq, PUBLICATION, f, value))
        for fi in rp.sends.get(f, ()):
            self._signal(end, (fi, f, value))

    # -- frames ---------------------------------------------------------------------------
    def _sender(self, f: int, job: Callable[[int], Any]) -> Callable[[int], Any]:
        """The job of unscheduled ``f`` that also updates its frames at its output instant."""
        sends = self.res.sends[f]

        def sender(t_now: int) -> Any:
            value = job(t_now)
            if value is not None:
                t_out = self.output_time()
                for fi in sends:
                    self.push(t_out, VISIBLE, self._signal, (fi, f, value))
            return value

        return sender

    def _signal(self, t_now: int, arg: tuple[int, int, Any]) -> None:
        """A carried function's new value reaches frame ``fi`` (the COM buffer); an on-event
        frame is queued (at once, or at the end of its minimum gap)."""
        fi, f, value = arg
        self.now = t_now
        self.signals[fi][f] = value
        fr = self.res.frames[fi]
        if not fr.on_event:
            return
        due = self.frame_last[fi] + fr.min_gap
        if t_now >= due:
            self._queue(t_now, fi, event=True)
        elif not self.frame_gap[fi]:
            self.frame_gap[fi] = True
            self.push(due, self.rel, self._after_gap, fi)

    def _after_gap(self, t_now: int, fi: int) -> None:
        self.frame_gap[fi] = False
        self._queue(t_now, fi, event=True)

    def _cycle(self, t_now: int, fi: int) -> None:
        self._queue(t_now, fi)
        self.push(t_now + self.res.frames[fi].period, self.rel, self._cycle, fi)

    def _queue(self, t_now: int, fi: int, event: bool = False) -> None:
        """Frame ``fi`` (it carries values) is pending from ``t_now`` (if it is not already)."""
        fr = self.res.frames[fi]
        bus = self.buses[fr.bus]
        if t_now - self.frame_queued[fi] < fr.interval:  # closer than the busy bound assumed: no skipping
            bus.skip = None
        self.frame_queued[fi] = t_now
        if event:
            self.frame_last[fi] = t_now
        bus.advance(t_now)
        bus.pending.setdefault(fi, t_now)
        self._next_arbitration(bus, t_now)

    def _next_arbitration(self, bus: Bus, t_now: int) -> None:
        """An arbitration entry at the next instant the bus is idle (none while a carried
        frame is on the wire: its end asks for one)."""
        if bus.carrying:
            return
        at = t_now if bus.on_wire < 0 else bus.free_at
        if bus.waiting != at:
            bus.waiting = at
            self.push(at, self.rel + 1, self._arbitrate, bus.index)

    def _arbitrate(self, t_now: int, b: int) -> None:
        """Bus idle: the pending frame with the lowest identifier is transmitted, carrying
        the latest values of its signals; it ends after its worst-case frame time."""
        bus = self.buses[b]
        if bus.waiting == t_now:
            bus.waiting = -1
        bus.advance(t_now)
        if not bus.idle:
            self._next_arbitration(bus, t_now)
            return
        if not bus.pending:
            return
        frames = self.res.frames
        fi = bus.winner()
        queued = bus.start(t_now, fi)
        fr = frames[fi]
        if fr.carries:
            bus.carrying = True
            self.push(t_now + fr.duration, VISIBLE, self._received, (fi, queued, t_now, dict(self.signals[fi])))
        else:  # interfering traffic won: a carried frame may still wait
            bus.on_wire, bus.free_at = fi, t_now + fr.duration
            if any(frames[k].carries for k in bus.pending):
                self._next_arbitration(bus, t_now)

    def _received(self, t_now: int, arg: tuple[int, int, int, dict[int, Any]]) -> None:
        """End of transmission: the values reach the readers behind the frame."""
        fi, _, _, values = arg
        fr: FramePlan = self.res.frames[fi]
        bus = self.buses[fr.bus]
        bus.advance(t_now)  # what was queued while it was on the wire waits: the bus was busy
        bus.carrying = False
        rp = self.res
        for s, readers in fr.readers:
            if s not in values:
                continue  # nothing published yet
            value = values[s]
            for r, slot, _, _, quiet, _ in readers:
                if r in rp.scheduled:
                    self.behaviors[r].inputs[slot] = value
                    if not quiet:
                        self._release(t_now, rp.triggers[r])
                else:
                    self.seq += 1
                    heappush(self.heap, (t_now, VISIBLE, self.seq, DELIVERY, r, (slot, value, None)))
        if bus.pending:
            self._next_arbitration(bus, t_now)


def _idle(t_now: int) -> None:
    """The engine's activation of a scheduled runnable that is no trigger: nothing (its task runs it)."""
    return None


def _fixed(phase: t.TimeDistribution | None) -> int:
    return phase.value_ns if isinstance(phase, t.Fixed) else 0


def draw_empirical(e: res.Empirical, u: float) -> int:
    """The value of an empirical execution time for the uniform double ``u`` in [0, 1):
    the first ``values[i]`` whose cumulative weight exceeds ``u * sum(weights)`` (so
    ``values[i]`` with probability ``weights[i] / sum(weights)``)."""
    total = sum(e.weights)
    x, acc = u * total, 0.0
    for v, w in zip(e.values_ns, e.weights, strict=True):
        acc += w
        if x < acc:
            return v
    return e.worst()
