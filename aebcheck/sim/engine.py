"""The discrete-event engine: a heap of entries ``(t, priority, sequence, kind, f, payload)``.

Generic over behaviors (it knows functions, activations, registers and links,
nothing of AEB). Semantics, with equations, in ``docs/semantics.md``:

* Time is integer ns; entries are ordered by time, then priority, then insertion
  order (``sequence``): at one instant every value becomes visible (priority
  :data:`VISIBLE`) before any function is activated, and activations run in
  data-flow order (priority ``1 + rank``, upstream first), so a reader activated
  at ``t`` sees a value published at ``t``, even by a job of execution time 0
  activated at ``t``. The entry's :class:`Kind` says what it does; it takes no
  part in the order.
* Periodic function ``f``: activations at ``phase_f + k period_f``. Triggered: one
  activation per value arriving at one of its inputs.
* A job activated at ``t`` reads its inputs at ``t`` and, if it has an effect,
  publishes its result at ``t + e`` (``e`` its execution time) into the function's
  last-is-best register. A reader on the same component sees it at ``t + e``; on
  another component after the latency of the link between the components.
* The run ends at an :attr:`Kind.END` entry: one at the instant after the horizon
  (before anything else then), and one before everything once every observed step
  has been recorded.
* Shortcuts (``shortcuts=True``, exact, tested against the plain path and against
  the plain reference engine of the tests): a periodic
  function whose behavior reports (``wake``) that no job can have an effect before
  some instant (or before an input arrives) is next activated at its first
  periodic instant at or after that; a triggered function is not activated by an
  arrival after which its behavior reports (``wake`` None) that a job would have
  no effect; a ``retired`` behavior (no further job can have an effect) is no
  longer activated; a periodic behavior that ``stays_awake`` is no longer asked
  once ``wake`` has returned its argument.
* A run processes at most ``MAX_EVENTS_PER_RUN`` entries; one more raises
  :class:`SimulationError` naming the function whose activations flood the queue.

The loop is SimPy's ``Environment.step`` repeated: pop the earliest entry and
hand it to the handler of its kind (:meth:`Engine.loop`).
"""

from __future__ import annotations

from enum import IntEnum
from heapq import heappop, heappush, heappushpop

from aebcheck.model.types import MAX_EVENTS_PER_RUN
from aebcheck.model.units import format_ns
from aebcheck.sim.plan import SimulationError
from aebcheck.sim.trace import NEVER


class Kind(IntEnum):
    """What a heap entry does when it is popped at its instant ``t``."""

    ACTIVATION = 0  # a job of function f starts (payload None)
    PUBLICATION = 1  # the result of a job of f becomes visible (payload: the value)
    DELIVERY = 2  # a value reaches an input of reader f over a link (payload: (slot, value, stamp))
    END = 3  # the run is over (the horizon is passed, or every observed step is recorded)


ACTIVATION, PUBLICATION, DELIVERY, END = Kind
#: Priority of publications and deliveries; an activation of ``f`` has ``1 + rank(f)``.
VISIBLE = 0
#: Pushed once every observed step has been recorded: it comes before everything.
COMPLETE = (-1, -1, 0, END, -1, None)
#: Entries processed after the limit to find the function that floods the queue.
FLOOD_WINDOW = 100_000


class Engine:
    """One run. ``plan`` is the compiled model (:class:`aebcheck.sim.plan.Plan`);
    ``behaviors`` the per-run behavior objects in function order; ``phases`` the
    drawn phases (None for triggered functions); ``exec_time(f)`` and
    ``latency(link)`` draw durations in ns."""

    __slots__ = ("plan", "behaviors", "phases", "exec_time", "latency", "shortcuts", "times", "pending",
                 "observers", "fixed_exec", "events", "job_f", "job_t", "job_out", "log", "heap",
                 "seq", "nxt", "period", "prio", "fanout", "jobs", "slots", "wakes", "stays_awake",
                 "obs_act", "obs_out", "dormant", "next_min", "stamps", "handlers")

    def __init__(self, plan, behaviors, phases, exec_time, latency, shortcuts: bool = True):
        self.plan, self.behaviors, self.phases = plan, behaviors, phases
        self.exec_time, self.latency, self.shortcuts = exec_time, latency, shortcuts
        self.times = [NEVER] * plan.columns  # per white-box step column
        self.pending = plan.observed_count
        self.observers, self.fixed_exec = plan.observers, plan.fixed_exec
        self.events = 0
        self.job_f, self.job_t, self.job_out = -1, 0, None
        #: None, or a list that receives ``(f, activation, output or None, published)`` per job
        self.log: list | None = None
        self.heap: list = []
        for b in behaviors:
            b.engine = self

    # -- recording (called by behaviors) -------------------------------------------
    def note(self, event: str, at_output: int | None = None) -> None:
        """Record a behavior event of the running job: at its activation and at its
        output instant (or ``at_output``, an absolute instant in ns)."""
        cols = self.observers.get((self.job_f, event))
        if cols is not None:
            self._record(cols, self.job_t, self.output_time() if at_output is None else at_output)

    def _record(self, cols, t_act: int, t_out: int) -> None:
        times = self.times
        for col, at_activation in cols:
            if times[col] == NEVER:
                times[col] = t_act if at_activation else t_out
                self.pending -= 1
                if not self.pending:  # the last observed step: the run is over
                    heappush(self.heap, COMPLETE)

    def output_time(self) -> int:
        """Output instant of the running job (its execution time is drawn once, on
        first use, so only jobs with an effect draw one)."""
        if self.job_out is None:
            e = self.fixed_exec[self.job_f]
            self.job_out = self.job_t + (e if e is not None else self.exec_time(self.job_f))
        return self.job_out

    # -- scheduling -------------------------------------------------------------------
    def push(self, t: int, priority: int, kind: Kind, f: int, payload=None) -> None:
        """Schedule an entry. The newest waits outside the heap until the next pop,
        where ``heappushpop`` returns it at once if it is the earliest (one heap
        operation saved per entry; the order is the same)."""
        seq = self.seq = self.seq + 1
        if self.nxt is None:
            self.nxt = (t, priority, seq, kind, f, payload)
        else:
            heappush(self.heap, (t, priority, seq, kind, f, payload))

    def grid(self, f: int, t: int) -> int:
        """First periodic instant of ``f`` at or after ``t``: ``phase + ceil((t - phase)/P) P``."""
        phase, period = self.phases[f], self.period[f]
        return phase if t <= phase else phase - ((phase - t) // period) * period

    # -- the handlers, one per kind ------------------------------------------------------
    def activate(self, t: int, f: int, _=None) -> None:
        """A job of ``f`` at ``t``: record, run it, schedule the next periodic
        activation, then its result (now if its execution time is 0)."""
        oa = self.obs_act[f]
        if oa is not None:
            self.obs_act[f] = None
            self._record(oa, t, t)
        self.job_f, self.job_t, self.job_out = f, t, None
        value = self.jobs[f](t)
        period = self.period[f]
        if period:
            if self.wakes[f] is None:
                self.push(t + period, self.prio[f], ACTIVATION, f)
            else:
                self.wake_up(t, f)
        log = self.log
        if value is None:
            if log is not None:
                log.append((f, t, self.job_out, False))
            return
        t_out = self.output_time()
        if log is not None:
            log.append((f, t, t_out, True))
        oo = self.obs_out[f]
        if oo is not None:
            self.obs_out[f] = None
            self._record(oo, t, t_out)
        if t_out == t:  # no entry needed: nothing of priority VISIBLE at t is left in the heap
            self.publish(t, f, value)
        elif self.fanout[f]:  # a publication nobody reads changes nothing
            self.push(t_out, VISIBLE, PUBLICATION, f, value)

    def wake_up(self, t: int, f: int) -> None:
        """Schedule the next activation of periodic ``f`` after its job at ``t`` as its
        behavior's ``wake`` and ``retired`` allow (the shortcut path)."""
        t_next = t + self.period[f]
        w = None if self.behaviors[f].retired else self.wakes[f](t_next)
        if w is None:  # asleep until an input arrives (publish() wakes it)
            self.dormant[f], self.next_min[f] = True, t_next
            return
        if w > t_next:
            t_next = self.grid(f, w)
        elif self.stays_awake[f]:  # awake now, so at every later instant: stop asking
            self.wakes[f] = None
        self.push(t_next, self.prio[f], ACTIVATION, f)

    def publish(self, t: int, f: int, value, targets=None) -> None:
        """``value`` of ``f`` becomes visible at ``t`` to ``targets`` (default: every
        reader of ``f``): at once on its component (and over a link whose latency is
        0 this time), after the link's latency elsewhere. In the register, it
        activates a triggered reader and wakes a dormant periodic one at its next
        periodic instant."""
        for reader, slot, link, random_link, periodic, reader_prio in self.fanout[f] if targets is None else targets:
            if link is not None:
                lat = self.latency(link)
                if lat:
                    self.push(t + lat, VISIBLE, DELIVERY, reader, (slot, value, (t, self.seq) if random_link else None))
                    continue
                if random_link:  # arrives now, so it is newer than any value still on the link
                    self.stamps[reader][slot] = (t, self.seq)
            self.slots[reader][slot] = value
            if periodic:
                if self.dormant[reader]:
                    self.dormant[reader] = False
                    self.push(self.grid(reader, max(t, self.next_min[reader])), reader_prio, ACTIVATION, reader)
            else:
                wake = self.wakes[reader]
                if wake is None or (not self.behaviors[reader].retired and wake(t) is not None):
                    self.push(t, reader_prio, ACTIVATION, reader)
                elif self.obs_act[reader] is not None:  # skipped, but an activation all the same
                    self._record(self.obs_act[reader], t, t)
                    self.obs_act[reader] = None

    def deliver(self, t: int, reader: int, payload) -> None:
        """A value reaches ``reader`` over a link (its last hop: no latency left); one
        overtaken by a newer value is dropped (last-is-best keeps the newest)."""
        slot, value, stamp = payload
        if stamp is not None:
            if stamp < self.stamps[reader][slot]:
                return
            self.stamps[reader][slot] = stamp
        self.publish(t, reader, value, ((reader, slot, None, False, self.period[reader] > 0, self.prio[reader]),))

    # -- the run ----------------------------------------------------------------------
    def loop(self, limit: int) -> bool:
        """Process at most ``limit`` entries (SimPy's ``step()``, repeated); returns
        whether the run is over. Counts them in ``self.events``."""
        heap, handlers = self.heap, self.handlers
        done = 0
        try:
            for done in range(limit):
                nxt = self.nxt
                if nxt is None:
                    t, _, _, kind, f, payload = heappop(heap)
                else:  # the newest entry, or an earlier one from the heap
                    t, _, _, kind, f, payload = heappushpop(heap, nxt)
                    self.nxt = None
                if kind is END:
                    return True
                handlers[kind](t, f, payload)
            done = limit
            return min(heap[0], self.nxt or heap[0])[3] is END  # the next entry would end it
        finally:
            self.events += done

    def run(self, horizon_ns: int, max_events: int | None = None) -> None:
        """Process entries until every observed step has been recorded, nothing is
        left to happen, or the next entry lies beyond the horizon; more than
        ``max_events`` (default :data:`MAX_EVENTS_PER_RUN`) is a :class:`SimulationError`.
        The run's state lives in the engine's slots, set up here; the handlers
        (:meth:`activate`, :meth:`publish`, :meth:`deliver`) schedule through :meth:`push`."""
        plan, behaviors = self.plan, self.behaviors
        n = len(behaviors)
        self.period, self.prio, self.fanout = plan.period, plan.prio, plan.fanout
        self.jobs = [b.job for b in behaviors]
        self.slots = [b.inputs for b in behaviors]
        # periodic: wake() consulted after each job; triggered: on each arrival
        self.wakes = [b.wake if c else None for b, c in zip(behaviors, plan.consult)] if self.shortcuts else [None] * n
        self.stays_awake = plan.stays_awake
        self.obs_act, self.obs_out = list(plan.obs_activation), list(plan.obs_output)  # None once recorded
        self.dormant, self.next_min = [False] * n, [0] * n
        self.stamps = [[(-1, -1)] * len(s) for s in self.slots] if plan.latent_links else None
        self.seq, self.nxt = 0, None
        self.handlers = [self.activate, self.publish, self.deliver]  # by Kind
        heap = self.heap
        heappush(heap, (horizon_ns + 1, -1, 0, END, -1, None))  # before anything at that instant
        if self.pending <= 0:
            heappush(heap, COMPLETE)
        for f, phase in enumerate(self.phases):
            if phase is not None:
                self.push(phase, self.prio[f], ACTIVATION, f)
        limit = MAX_EVENTS_PER_RUN if max_events is None else max_events
        if not self.loop(limit):  # one entry too many: find the function that floods the queue
            activations = [0] * n
            activate = self.activate

            def counted(t: int, f: int, _=None) -> None:
                activations[f] += 1
                activate(t, f)

            self.handlers[ACTIVATION] = counted
            self.loop(FLOOD_WINDOW)
            raise _flood(plan, activations, limit)
        times = self.times
        for col, t in enumerate(times):
            if t > horizon_ns:
                times[col] = NEVER


def _flood(plan, activations: list[int], limit: int) -> SimulationError:
    """The error for a run beyond ``limit`` entries, naming the function activated
    most often in the window after the limit."""
    f = max(range(len(activations)), key=activations.__getitem__)
    fn = plan.functions[f]
    how = f"every {format_ns(plan.period[f])}" if plan.period[f] else "on each arriving value"
    return SimulationError(
        f"function {fn.id!r} floods the event queue: the run exceeds the limit of {limit:,} events per run "
        f"(docs/semantics.md) and {activations[f]:,} of the next {FLOOD_WINDOW:,} events were activations of "
        f"{fn.id!r}, activated {how}; lengthen its period or shorten simulation.horizon")
