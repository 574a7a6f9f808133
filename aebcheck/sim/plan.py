"""A model compiled for the engine: indices, periods, readers, observers.

Compiled once per model (per chunk of runs); everything per-run lives in
:mod:`aebcheck.sim.run`. A plan is built in the process that runs it (it is not
sent to workers: they receive the model and compile their own).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

from aebcheck import physics
from aebcheck.behaviors.declaration import Declaration, RangeSource
from aebcheck.behaviors.runtime import Behavior
from aebcheck.errors import AebcheckError
from aebcheck.model import registry
from aebcheck.model import types as t
from aebcheck.sim.resplan import ResourcePlan, compile_resources


class SimulationError(AebcheckError, ValueError):
    """The model cannot be simulated (a problem the loader's checks did not catch)."""


#: a reader of a function's output: (reader index, input slot, link index or None,
#: random latency, arrivals leave its activations alone, activation priority); see Plan.fanout
Reader = tuple[int, int, int | None, bool, bool, int]
#: the white-box step columns that observe one event: ((column, at_activation), ...)
Observers = tuple[tuple[int, bool], ...]


@dataclass(frozen=True)
class Plan:
    model: t.Model
    functions: tuple[t.Function, ...]
    behavior_types: tuple[type[Behavior], ...]
    #: per function, its parameters as each run's behavior receives them: read-only
    #: views of plain dicts, copied once here, so a run reads them at dict speed
    params: tuple[Mapping[str, object], ...]
    period: tuple[int, ...]  # ns; 0 for triggered functions
    fixed_exec: tuple[int | None, ...]  # ns; None when drawn per job
    fixed_phase: tuple[int | None, ...]  # per function: fixed phase ns (None: triggered or random)
    random_phases: tuple[tuple[int, int, int], ...]  # (function, min_ns, max_ns) of random phases
    latent_links: bool  # some reader is behind a link with non-zero latency
    rank: tuple[int, ...]  # data-flow order: activations at one instant run upstream first
    prio: tuple[int, ...]  # heap priority of each function's activations: 1 + rank
    uniform_heads: tuple[tuple[int, int], ...]  # (function, uniforms its behavior wants prefetched)
    stays_awake: tuple[bool, ...]  # per function: :attr:`Behavior.stays_awake`
    consult: tuple[bool, ...]  # per function: the shortcut path calls its ``wake`` (overridden)
    random: tuple[bool, ...]  # per function: its behavior draws (gets a stream)
    #: per function, its readers: (reader index, input slot, link index or None when no
    #: latency, whether the link's latency is random, i.e. values may overtake each other,
    #: whether an arrival leaves the reader's activations alone (it is periodic, or the
    #: input does not trigger it), its activation priority)
    fanout: tuple[tuple[Reader, ...], ...]
    observers: dict[tuple[int, str], Observers]  # (function index, event) -> its observers
    obs_activation: tuple[Observers | None, ...]  # per function: observers of its generic ``activation`` event
    obs_output: tuple[Observers | None, ...]  # per function: observers of its generic ``output`` event
    columns: int  # white-box observed steps, one column each
    observed_count: int  # columns a function event fills (scenario columns excluded)
    scenario_columns: tuple[tuple[int, str], ...]  # (column, scenario event)
    step_ids: tuple[str, ...]  # every step of every chain: the Batch columns
    step_source: tuple[int, ...]  # per step id: the column of its realizing white-box step (-1: none)
    t_pre_ns: int  # time from the start of the run to t0
    d0: float  # m; the gap at t0: the largest maximum range of the range sources (a braking lead: its headway)
    #: before it the object is beyond every range source: t0, or 0 for a lead that starts within range
    t_in_ns: int = 0
    #: the object ahead, built once (:data:`physics.STATIONARY` itself when it stands,
    #: so that each run's world tells a stationary object by identity)
    target: physics.Target = physics.STATIONARY
    #: the cores, tasks and buses (docs/semantics.md, section 6); None: a model without
    #: resources, simulated exactly as before
    resources: ResourcePlan | None = None


def _rank(functions: tuple[t.Function, ...], index: dict[str, int]) -> tuple[int, ...]:
    """Topological order of the data flow (Kahn, model order among ready functions;
    functions on a cycle keep model order after the others)."""
    n = len(functions)
    preds = [{index[i] for i in f.inputs} - {k} for k, f in enumerate(functions)]
    rank = [0] * n
    done: set[int] = set()
    while len(done) < n:
        ready = [k for k in range(n) if k not in done and preds[k] <= done]
        if not ready:  # a cycle: take the first remaining function
            ready = [min(k for k in range(n) if k not in done)]
        for k in ready[:1]:
            rank[k] = len(done)
            done.add(k)
    return tuple(rank)


def triggers(f: t.Function, decl: Declaration, slot: int) -> bool:
    """An arrival at input ``slot`` of ``f`` activates it (when it is triggered): the
    behavior's input triggers and the model does not write it ``triggers: false``."""
    return decl.inputs[slot].triggers and f.inputs[slot] not in f.quiet


def compile_plan(model: t.Model) -> Plan:
    """Resolve ids to indices and check what the engine relies on."""
    functions = model.functions
    index = {f.id: k for k, f in enumerate(functions)}
    behaviors = registry.current()
    decls: list[Declaration] = []
    for f in functions:
        try:
            decl = behaviors[f.behavior]
        except registry.UnknownBehavior as exc:
            raise SimulationError(f"function {f.id!r}: {exc}") from None
        arity = len(decl.inputs)
        if not decl.accepts(len(f.inputs)):
            raise SimulationError(
                f"function {f.id!r}: behavior {f.behavior!r} takes {arity} input(s), got {len(f.inputs)}"
            )
        if isinstance(f.activation, t.Triggered) and not any(triggers(f, decl, k) for k in range(len(f.inputs))):
            raise SimulationError(f"function {f.id!r} is triggered but has no input that triggers it")
        decls.append(decl)
    types = [d.simulation for d in decls]
    links = {(lk.source, lk.target): k for k, lk in enumerate(model.links)}
    readers: list[list[tuple[int, int, int | None, bool, bool]]] = [[] for _ in functions]
    for r, f in enumerate(functions):
        for slot, src in enumerate(f.inputs):
            if src not in index:
                raise SimulationError(f"function {f.id!r}: unknown input {src!r}")
            s = index[src]
            link, random_link = None, False
            a, b = functions[s].component, f.component
            if a != b:
                if (a, b) not in links:
                    raise SimulationError(
                        f"function {f.id!r} reads {src!r} across components {a!r} -> {b!r} but no link connects them"
                    )
                lk = links[(a, b)]
                lat = model.links[lk].latency
                link = None if isinstance(lat, t.Fixed) and lat.value_ns == 0 else lk
                random_link = isinstance(lat, t.UniformTime)
            quiet = isinstance(f.activation, t.Triggered) and not triggers(f, decls[r], slot)
            if quiet and link is not None:  # the engine activates every reader at the end of a link
                raise SimulationError(
                    f"function {f.id!r}: its input {src!r} does not trigger it, which the engine "
                    "supports only on one component or over a link without latency"
                )
            readers[s].append((r, slot, link, random_link, quiet))
    observers: dict[tuple[int, str], list[tuple[int, bool]]] = {}
    scenario_columns, columns, white = [], 0, {}
    for step in model.steps:
        if step.observes is None:
            continue
        obs, col = step.observes, columns
        white[step.id], columns = col, columns + 1
        if obs.function is None:
            scenario_columns.append((col, obs.event))
        else:
            observers.setdefault((index[obs.function], obs.event), []).append((col, obs.at == "activation"))
    periodic = [f.activation for f in functions if isinstance(f.activation, t.Periodic)]
    t_pre = max(
        (
            max(p.period_ns, p.phase.max_ns if isinstance(p.phase, t.UniformTime) else p.phase.value_ns)
            for p in periodic
        ),
        default=0,
    )
    ranges = [
        d.role.profile(f.params).max_range
        for f, d in zip(functions, decls, strict=True)
        if isinstance(d.role, RangeSource)
    ]
    if scenario_columns and not ranges:
        raise SimulationError("the scenario event object_in_range needs a range-source function (its maximum range)")
    step_ids = tuple(s.id for s in model.steps)
    rank = _rank(functions, index)
    period = tuple(f.activation.period_ns if isinstance(f.activation, t.Periodic) else 0 for f in functions)
    wakes = tuple(c.wake is not Behavior.wake for c in types)  # overridden: may skip activations
    plan = Plan(
        model=model,
        functions=functions,
        behavior_types=tuple(types),
        params=tuple(MappingProxyType(dict(f.params)) for f in functions),
        period=period,
        fixed_phase=tuple(
            f.activation.phase.value_ns
            if isinstance(f.activation, t.Periodic) and isinstance(f.activation.phase, t.Fixed)
            else None
            for f in functions
        ),
        random_phases=tuple(
            (k, f.activation.phase.min_ns, f.activation.phase.max_ns)
            for k, f in enumerate(functions)
            if isinstance(f.activation, t.Periodic) and isinstance(f.activation.phase, t.UniformTime)
        ),
        latent_links=any(r[2] is not None for rs in readers for r in rs),
        fixed_exec=tuple(f.execution.value_ns if isinstance(f.execution, t.Fixed) else None for f in functions),
        rank=rank,
        prio=tuple(1 + r for r in rank),
        fanout=tuple(
            tuple((r, slot, link, rl, period[r] > 0 or quiet, 1 + rank[r]) for r, slot, link, rl, quiet in rs)
            for rs in readers
        ),
        stays_awake=tuple(c.stays_awake for c in types),
        random=tuple(c.random for c in types),
        consult=wakes,
        uniform_heads=tuple((k, c.uniforms_ahead) for k, c in enumerate(types) if c.uniforms_ahead),
        observers={k: tuple(v) for k, v in observers.items()},
        columns=columns,
        obs_activation=tuple(
            tuple(observers[(k, "activation")]) if (k, "activation") in observers else None
            for k in range(len(functions))
        ),
        obs_output=tuple(
            tuple(observers[(k, "output")]) if (k, "output") in observers else None for k in range(len(functions))
        ),
        observed_count=columns - len(scenario_columns),
        scenario_columns=tuple(scenario_columns),
        step_ids=step_ids,
        step_source=tuple(white.get(model.realization(s), -1) for s in step_ids),
        t_pre_ns=t_pre,
        d0=encounter_start(model.scenario, max(ranges, default=0.0)),
        t_in_ns=0 if model.scenario.headway is not None else t_pre,
        target=_target(model.scenario),
    )
    return _scheduled(plan, index) if model.resources.used else plan


def _scheduled(plan: Plan, index: dict[str, int]) -> Plan:
    """The plan of a model with resources: the runnables of tasks are activated by their
    tasks (no period, phase or shortcut of their own in the engine; their generic events
    recorded by the scheduler), the readers behind a frame reached by the frame."""
    res, fanout = compile_resources(plan.model, index, plan.fanout, plan.obs_activation, plan.obs_output)
    mine = res.scheduled

    def unless(values: tuple[object, ...], empty: object) -> tuple[object, ...]:
        return tuple(empty if f in mine else v for f, v in enumerate(values))

    return replace(
        plan,
        period=unless(plan.period, 0),  # type: ignore[arg-type]
        fixed_phase=unless(plan.fixed_phase, None),  # type: ignore[arg-type]
        random_phases=tuple(p for p in plan.random_phases if p[0] not in mine),
        consult=unless(plan.consult, False),  # type: ignore[arg-type]
        obs_activation=unless(plan.obs_activation, None),  # type: ignore[arg-type]
        obs_output=unless(plan.obs_output, None),  # type: ignore[arg-type]
        fanout=fanout,
        t_pre_ns=max(plan.t_pre_ns, res.t_pre),
        resources=res,
    )


def _target(scenario: t.Scenario) -> physics.Target:
    """The scenario's object; :data:`physics.STATIONARY` itself for a stationary one."""
    target = scenario.target  # a new Target at each access (a property)
    return physics.STATIONARY if target == physics.STATIONARY else target


def encounter_start(scenario: t.Scenario, max_range: float) -> float:
    """The gap at t0 [m]: the range sources' largest maximum range, as the object comes
    into range; a braking lead's headway (it is within range from the start)."""
    return max_range if scenario.headway is None else scenario.headway
