"""A plain reference engine, written from ``docs/semantics.md`` (sections 1, 2 and 4)
and nothing else: no shortcuts, no inlining, no economies, no prefetched draws.

Every activation of every function is a heap entry and runs its job; every
publication is an entry, also one that nobody reads or that happens at the job's
own activation instant; every register keeps the value of the latest
publication, whatever the link. It shares with :mod:`aebcheck.sim` only what the
semantics leave to them: the behavior classes (what a job computes), the world
(the scenario's closed forms) and the random streams of :mod:`aebcheck.sim.draws`.
``tests/sim/test_reference_engine.py`` diffs it against the fast engine.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

from aebcheck import physics
from aebcheck.behaviors.declaration import RangeSource
from aebcheck.model import registry
from aebcheck.model import types as t
from aebcheck.sim import draws
from aebcheck.sim.trace import NEVER
from aebcheck.sim.world import World

VISIBLE = 0  # priority of a value becoming visible; an activation of f has 1 + rank(f)


@dataclass(frozen=True)
class Run:
    """One run: the ego speed, per step id its instant (NEVER if it did not occur),
    speed and gap, and every job ``(function, activation, output or None, published)``
    in the order the jobs ran."""

    v0: float
    times: dict[str, int]
    speed: dict[str, float]
    gap: dict[str, float]
    jobs: list[tuple[int, int, int | None, bool]]


def data_flow_rank(functions: tuple[t.Function, ...]) -> list[int]:
    """Kahn's topological order of the inputs, taking the first ready function in
    model order each time; when none is ready (a cycle), the first remaining one."""
    ids = [f.id for f in functions]
    ranked: list[str] = []
    rank = [0] * len(functions)
    while len(ranked) < len(functions):
        remaining = [k for k, fid in enumerate(ids) if fid not in ranked]
        ready = [k for k in remaining if all(i in ranked or i == ids[k] for i in functions[k].inputs)]
        chosen = ready[0] if ready else remaining[0]
        rank[chosen] = len(ranked)
        ranked.append(ids[chosen])
    return rank


class ReferenceEngine:
    """The engine interface that behaviors use (``note``, ``output_time``) and the run."""

    def __init__(self, model: t.Model, run_index: int, seed: int):
        self.model, self.run_index, self.seed = model, run_index, seed
        functions = model.functions
        self.functions = functions
        self.index = {f.id: k for k, f in enumerate(functions)}
        self.rank = data_flow_rank(functions)
        periodic = [f.activation for f in functions if isinstance(f.activation, t.Periodic)]
        # section 2: T_pre = max over periodic functions of max(P_f, phase_f max); t0 = T_pre
        t_pre = max(
            (
                max(p.period_ns, p.phase.max_ns if isinstance(p.phase, t.UniformTime) else p.phase.value_ns)
                for p in periodic
            ),
            default=0,
        )
        # section 2: the object is at the largest maximum range of the range sources at t0
        decls = [registry.current()[f.behavior] for f in functions]
        d0 = max(
            (
                d.role.profile(f.params).max_range
                for f, d in zip(functions, decls, strict=True)
                if isinstance(d.role, RangeSource)
            ),
            default=0.0,
        )
        ego = model.scenario.ego_speed
        self.v0 = draws.draw_value(ego, draws.stream(seed, run_index, draws.SCENARIO) if draws.is_random(ego) else None)
        braking = model.vehicle.braking
        self.world = World(t_pre, d0, self.v0, braking.a_const, braking.t_response_ns)
        # section 4: one phase word per periodic function with a random phase, in model order
        random_phases = [
            k
            for k, f in enumerate(functions)
            if isinstance(f.activation, t.Periodic) and isinstance(f.activation.phase, t.UniformTime)
        ]
        words = (
            draws.bits(seed, run_index, draws.PHASES).random_raw(len(random_phases)).tolist() if random_phases else []
        )
        self.phase: list[int | None] = []
        for k, f in enumerate(functions):
            if not isinstance(f.activation, t.Periodic):
                self.phase.append(None)
            elif isinstance(f.activation.phase, t.Fixed):
                self.phase.append(f.activation.phase.value_ns)
            else:
                phase = f.activation.phase
                self.phase.append(draws.phase_from_word(words[random_phases.index(k)], phase.min_ns, phase.max_ns))
        self.behaviors = []
        for k, f in enumerate(functions):
            cls = decls[k].simulation
            rng = draws.Stream(seed, run_index, draws.BEHAVIOR, k) if cls.random else None
            behavior = cls(f.params, self.world, rng)
            behavior.engine = self
            self.behaviors.append(behavior)
        self.exec_streams: dict[int, object] = {}
        self.latency_streams: dict[int, object] = {}
        # the steps: (step id, function index or None for the scenario, event, at)
        self.observed = []
        for s in model.steps:
            if s.observes is not None:
                f = None if s.observes.function is None else self.index[s.observes.function]
                self.observed.append((s.id, f, s.observes.event, s.observes.at))
        self.recorded: dict[str, int] = {}
        for sid, f, event, _ in self.observed:
            if f is None and event == "object_in_range":
                self.recorded[sid] = self.world.t0
        # register stamps: (publication instant, publication number) of the value each input holds
        self.stamps = [[(-1, -1)] * len(f.inputs) for f in functions]
        self.heap: list = []
        self.sequence = 0
        self.publications = 0
        self.job: tuple[int, int] | None = None  # (function, activation) of the running job
        self.job_output: int | None = None
        self.jobs: list[tuple[int, int, int | None, bool]] = []

    # -- what behaviors call ------------------------------------------------------------
    def output_time(self) -> int:
        """The running job's output instant: its activation plus its execution time,
        drawn (when random) the first time it is needed."""
        if self.job_output is None:
            f, activation = self.job
            self.job_output = activation + self.execution_time(f)
        return self.job_output

    def note(self, event: str, at_output: int | None = None) -> None:
        """A behavior event of the running job: every step observing it that has not
        occurred yet occurs now, at the job's activation or at its output (``at_output``
        if given; else the job's output instant, which gives the job one)."""
        f, activation = self.job
        steps = [(sid, at) for sid, g, ev, at in self.observed if g == f and ev == event]
        if not steps:
            return
        output = self.output_time() if at_output is None else at_output
        for sid, at in steps:
            if sid not in self.recorded:
                self.recorded[sid] = activation if at == "activation" else output

    # -- draws -----------------------------------------------------------------------------
    def execution_time(self, f: int) -> int:
        dist = self.functions[f].execution
        if isinstance(dist, t.Fixed):
            return dist.value_ns
        if f not in self.exec_streams:
            self.exec_streams[f] = draws.stream(self.seed, self.run_index, draws.EXECUTION, f)
        return draws.draw_time(dist, self.exec_streams[f])

    def link_latency(self, link: int) -> int:
        dist = self.model.links[link].latency
        if isinstance(dist, t.Fixed):
            return dist.value_ns
        if link not in self.latency_streams:
            self.latency_streams[link] = draws.stream(self.seed, self.run_index, draws.LATENCY, link)
        return draws.draw_time(dist, self.latency_streams[link])

    # -- the queue ------------------------------------------------------------------------
    def schedule(self, time_ns: int, priority: int, kind: str, f: int, payload=None) -> None:
        self.sequence += 1
        heapq.heappush(self.heap, (time_ns, priority, self.sequence, kind, f, payload))

    def activation_priority(self, f: int) -> int:
        return 1 + self.rank[f]

    def all_observed_recorded(self) -> bool:
        return all(sid in self.recorded for sid, f, _, _ in self.observed if f is not None)

    # -- the run ---------------------------------------------------------------------------
    def run(self) -> Run:
        horizon = self.model.simulation.horizon_ns
        for f, phase in enumerate(self.phase):
            if phase is not None:
                self.schedule(phase, self.activation_priority(f), "activation", f)
        while not self.all_observed_recorded() and self.heap:
            time_ns, _, _, kind, f, payload = heapq.heappop(self.heap)
            if time_ns > horizon:
                break
            if kind == "activation":
                self.activate(time_ns, f)
            elif kind == "publication":
                self.publish(time_ns, f, payload)
            else:
                reader, slot, value, stamp = payload
                self.arrive(time_ns, reader, slot, value, stamp)
        return self.result(horizon)

    def activate(self, time_ns: int, f: int) -> None:
        """A job: the generic event ``activation``, the behavior's job, the next periodic
        activation, and (with a result) the event ``output`` and the publication."""
        self.job, self.job_output = (f, time_ns), None
        self.note("activation", time_ns)
        value = self.behaviors[f].job(time_ns)
        activation = self.functions[f].activation
        if isinstance(activation, t.Periodic):
            self.schedule(time_ns + activation.period_ns, self.activation_priority(f), "activation", f)
        if value is None:
            self.jobs.append((f, time_ns, self.job_output, False))
            return
        output = self.output_time()
        self.jobs.append((f, time_ns, output, True))
        self.note("output")
        self.schedule(output, VISIBLE, "publication", f, value)

    def publish(self, time_ns: int, f: int, value) -> None:
        """The value reaches every reader (model order, then input order): on the
        publisher's component at once; elsewhere after the link's latency (drawn per
        value crossing the link), at once when that latency is 0."""
        self.publications += 1
        stamp = (time_ns, self.publications)
        source = self.functions[f]
        for r, reader in enumerate(self.functions):
            for slot, input_id in enumerate(reader.inputs):
                if input_id != source.id:
                    continue
                latency = 0
                if reader.component != source.component:
                    link = next(
                        k
                        for k, lk in enumerate(self.model.links)
                        if (lk.source, lk.target) == (source.component, reader.component)
                    )
                    latency = self.link_latency(link)
                if latency == 0:
                    self.arrive(time_ns, r, slot, value, stamp)
                else:
                    self.schedule(time_ns + latency, VISIBLE, "delivery", r, (r, slot, value, stamp))

    def arrive(self, time_ns: int, reader: int, slot: int, value, stamp) -> None:
        """Last-is-best: the register keeps the value of the latest publication; a value
        older than the one it holds is dropped. A value kept activates a triggered reader."""
        if stamp < self.stamps[reader][slot]:
            return
        self.stamps[reader][slot] = stamp
        self.behaviors[reader].inputs[slot] = value
        if isinstance(self.functions[reader].activation, t.Triggered):
            self.schedule(time_ns, self.activation_priority(reader), "activation", reader)

    def result(self, horizon: int) -> Run:
        times, speed, gap = {}, {}, {}
        for s in self.model.steps:
            realized = self.model.realization(s.id)
            tm = self.recorded.get(realized, NEVER)
            if tm > horizon:
                tm = NEVER
            times[s.id] = tm
            if tm == NEVER:
                speed[s.id], gap[s.id] = math.nan, math.nan
            else:
                speed[s.id], gap[s.id] = self.world.state(tm)
        return Run(self.v0, times, speed, gap, self.jobs)


def simulate_reference(model: t.Model, run_index: int, seed: int) -> Run:
    """Run ``run_index`` of ``seed`` on the reference engine."""
    braking = model.vehicle.braking
    engine = ReferenceEngine(model, run_index, seed)
    assert engine.v0 > physics.min_braking_speed(braking.a_const, braking.t_response_ns / 1e9)
    return engine.run()
