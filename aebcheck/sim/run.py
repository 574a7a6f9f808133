"""One Monte Carlo run: draw, simulate, record (``simulate_run``).

The run starts at time 0 with the object at ``d0 + v0 T_pre``; ``T_pre`` (the
largest period or phase of a periodic function) puts every phase, drawn per run,
before ``t0 = T_pre``, the instant the object is at ``d0``, the largest maximum
range of the range sources (step ``object_in_range``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from aebcheck import physics
from aebcheck.model import types as t
from aebcheck.sim import draws
from aebcheck.sim.cores import Recorder, ResourceEngine
from aebcheck.sim.engine import Engine, JobRecord
from aebcheck.sim.plan import Plan, SimulationError, compile_plan
from aebcheck.sim.trace import NEVER, StepRecord, Trace
from aebcheck.sim.world import MovingWorld, World

NAN = math.nan
#: one run's prefetched draws: its phase words (None without random phases) and
#: per function its prefetched uniforms (:func:`draws.prefetch`)
Drawn = tuple[list[int] | None, dict[int, list[float]]]
#: ``(random_phases, words) -> phases``: a run's random phases (ns) from their words
PhaseMap = Callable[[tuple[tuple[int, int, int], ...], list[int]], list[int]]
#: one run: (v0, times, speed, gap, events), one entry per step (or white-box column)
Row = tuple[float, list[int], list[float], list[float], int]


def _not_drawn(index: int) -> int:
    """The sampler of a model whose durations are all fixed: the engine never calls it."""
    raise SimulationError(f"internal error: a fixed duration ({index}) was drawn")


def _exec_sampler(plan: Plan, seed: int, run_index: int) -> Callable[[int], int]:
    rngs: dict[int, np.random.Generator] = {}

    def exec_time(f: int) -> int:  # only called for drawn execution times
        if f not in rngs:
            rngs[f] = draws.stream(seed, run_index, draws.EXECUTION, f)
        return draws.draw_time(plan.functions[f].execution, rngs[f])

    return exec_time


def _latency_sampler(plan: Plan, seed: int, run_index: int) -> Callable[[int], int]:
    rngs: dict[int, np.random.Generator] = {}

    def latency(link: int) -> int:
        dist = plan.model.links[link].latency
        if isinstance(dist, t.Fixed):
            return dist.value_ns
        if link not in rngs:
            rngs[link] = draws.stream(seed, run_index, draws.LATENCY, link)
        return draws.draw_time(dist, rngs[link])

    return latency


def run_row(
    plan: Plan,
    seed: int,
    run_index: int,
    shortcuts: bool = True,
    drawn: Drawn | None = None,
    expand: bool = True,
    log: list[JobRecord] | None = None,
    stream: Callable[..., draws.Stream] = draws.Stream,
    phases_from: PhaseMap | None = None,
    recorder: Recorder | None = None,
    execution: Callable[[Engine], None] | None = None,
) -> Row:
    """Simulate run ``run_index``; returns ``(v0, times, speed, gap, events)`` with one
    entry per ``plan.step_ids`` (NEVER / NaN for steps that did not occur), or with
    ``expand=False`` one per white-box column (``plan.step_source`` maps steps to them).

    ``drawn``: this run's prefetched ``(phase words, {function: uniforms})``
    (:func:`draws.prefetch`), or None to draw them here (the same numbers).
    ``log``: a list that receives every job as ``(f, activation, output, published)``.
    ``stream``: the class (or factory) of the behaviors' streams, called as
    ``stream(seed, run, purpose, index, head)``; importance sampling passes a biased one,
    and ``phases_from(random_phases, words)``: the random phases from their words (None:
    uniform, by multiply-shift).
    ``recorder``: for a model with resources, receives its schedule (:mod:`aebcheck.sim.schedule`).
    ``execution(engine)``: called before the run, importance sampling's biased execution times
    (:mod:`aebcheck.sim.rare`: it replaces ``engine.exec_time`` and ``exec_of``)."""
    model = plan.model
    scen = model.scenario.ego_speed
    v0 = draws.draw_value(scen, draws.stream(seed, run_index, draws.SCENARIO) if draws.is_random(scen) else None)
    braking = model.vehicle.braking
    if not v0 > physics.min_braking_speed(braking.a_const, braking.t_response_ns / 1e9):
        raise SimulationError(
            f"run {run_index}: ego speed {v0:g} m/s is too low for the two-phase braking "
            f"profile (the vehicle would stop within t_response; needs v0 > a_const t_response / 2)"
        )
    cruise = (plan.t_pre_ns, plan.d0, v0, braking.a_const, braking.t_response_ns, plan.t_in_ns)
    world = World(*cruise) if plan.target is physics.STATIONARY else MovingWorld(plan.target, *cruise)
    phases: list[int | None] = list(plan.fixed_phase)
    if drawn is None:
        words = (
            draws.bits(seed, run_index, draws.PHASES).random_raw(len(plan.random_phases)).tolist()
            if plan.random_phases
            else None
        )
        heads: dict[int, list[float]] = {}
    else:
        words, heads = drawn
    if words and phases_from is not None:  # importance sampling: biased phases
        for (f, _, _), value in zip(plan.random_phases, phases_from(plan.random_phases, words), strict=True):
            phases[f] = value
    elif words:  # one word per random phase, in function order
        for (f, lo, hi), word in zip(plan.random_phases, words, strict=True):
            phases[f] = lo + ((word * (hi - lo + 1)) >> 64)  # draws.phase_from_word, inline
    Stream = stream  # looked up once, not once per function
    behaviors = [
        cls(params, world, Stream(seed, run_index, draws.BEHAVIOR, k, heads.get(k)) if random else None)
        for k, (params, cls, random) in enumerate(zip(plan.params, plan.behavior_types, plan.random, strict=True))
    ]
    # samplers only where something is random (fixed times never reach them)
    exec_time = _exec_sampler(plan, seed, run_index) if None in plan.fixed_exec else _not_drawn
    latency = _latency_sampler(plan, seed, run_index) if plan.latent_links else _not_drawn
    if plan.resources is None:
        engine = Engine(plan, behaviors, phases, exec_time, latency, shortcuts)
    else:  # cores and buses (docs/semantics.md, section 6)
        engine = ResourceEngine(plan, behaviors, phases, exec_time, latency, shortcuts)
        engine.attach(seed, run_index, recorder)
    engine.log = log
    if execution is not None:
        execution(engine)
    for col, event in plan.scenario_columns:
        if event == "object_in_range":
            engine.times[col] = world.t0
    try:
        engine.run(model.simulation.horizon_ns)
    except SimulationError as exc:  # too many events: say which run
        raise SimulationError(f"run {run_index}: {exc}") from None
    white = engine.times
    state = world.state
    states = [(NAN, NAN) if tm == NEVER else state(tm) for tm in white]
    speed, gap = (list(c) for c in zip(*states, strict=True)) if states else ([], [])  # transposed in C
    if not expand:
        return v0, white, speed, gap, engine.events
    # black-box steps repeat their realization's record; step_source -1 (none) reads the extra NEVER
    white, speed, gap = [*white, NEVER], [*speed, NAN], [*gap, NAN]
    src = plan.step_source
    return v0, [white[k] for k in src], [speed[k] for k in src], [gap[k] for k in src], engine.events


_PLANS: dict[int, tuple[object, Plan]] = {}
V = TypeVar("V")


def by_identity(cache: dict[int, tuple[object, V]], key: object, build: Callable[[], V]) -> V:
    """``build()``, cached in ``cache`` by the identity of ``key`` (a few entries: the
    models of one command), so that repeated calls compile once."""
    hit = cache.get(id(key))
    if hit is None or hit[0] is not key:
        if len(cache) > 8:
            cache.clear()
        hit = cache[id(key)] = (key, build())
    return hit[1]


def plan_for(model: t.Model) -> Plan:
    """The compiled plan of ``model`` (cached by identity for repeated calls)."""
    return by_identity(_PLANS, model, lambda: compile_plan(model))


def simulate_run(model: t.Model, run_index: int, seed: int, *, shortcuts: bool = True) -> Trace:
    """Run ``run_index`` of a simulation with ``seed``: a :class:`Trace` with a record
    per step (black-box steps carry their realization's values)."""
    plan = plan_for(model)
    v0, times, speed, gap, events = run_row(plan, seed, run_index, shortcuts)
    return Trace(
        run_index,
        v0,
        {sid: StepRecord(tm, v, d) for sid, tm, v, d in zip(plan.step_ids, times, speed, gap, strict=True)},
        events,
    )


__all__ = ["SimulationError", "plan_for", "run_row", "simulate_run"]
