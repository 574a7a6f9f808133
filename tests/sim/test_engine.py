"""Engine semantics on small synthetic models: tie-breaking, last-is-best,
triggered activation, link latency, horizon and steps that never occur."""

from __future__ import annotations

import dataclasses
import gc

import numpy as np
import pytest

from aebcheck.behaviors import Behavior, Declaration, Event, Forward, Input, Timing
from aebcheck.model import registry
from aebcheck.model import types as t
from aebcheck.sim import SimulationError, simulate, simulate_run
from aebcheck.sim.run import plan_for, run_row
from aebcheck.sim.trace import NEVER

MS = 1_000_000
LOG: list[tuple[str, int, tuple]] = []


class Echo(Behavior):
    """Test behavior: logs each job (name, t, inputs) and publishes its activation instant."""

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.name = params["name"]

    def job(self, t):
        LOG.append((self.name, t, tuple(self.inputs)))
        self.engine.note("echo")
        return t


class Source(Echo):
    pass


class Pair(Echo):
    pass


_ECHO = (Event("echo", "every job", Timing.DATA),)
SOURCE = Declaration("test.source", "a source", (), (), "instant", _ECHO, Forward(), Source)
ECHO = Declaration("test.echo", "an echo", (), (Input("instant"),), "instant", _ECHO, Forward(), Echo)
#: reads two inputs; only the first triggers it
PAIR = Declaration(
    "test.pair",
    "an echo of two inputs",
    (),
    (Input("instant"), Input("instant", triggers=False)),
    "instant",
    _ECHO,
    Forward(),
    Pair,
)


class Tally(Echo):
    """Test behavior with two inputs: publishes ``(t, k)`` at its ``k``-th job."""

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.k = 0

    def job(self, t):
        super().job(t)
        self.k += 1
        return (t, self.k)


TALLY = Declaration(
    "test.tally", "a tally of two inputs", (), (Input("instant"), Input("instant")), "instant", _ECHO, Forward(), Tally
)


@pytest.fixture
def echo_library():
    with registry.registered(SOURCE, ECHO, PAIR, TALLY):
        LOG.clear()
        yield LOG


def fn(fid, behavior, activation, execution=0, inputs=(), component="ecu"):
    return t.Function(
        id=fid,
        title=fid,
        component=component,
        behavior=behavior,
        params={"name": fid},
        activation=activation,
        execution=t.Fixed(execution),
        inputs=tuple(inputs),
    )


def periodic(period_ms, phase_ms=0):
    return t.Periodic(period_ms * MS, t.Fixed(phase_ms * MS))


def model_of(baseline, functions, links=(), horizon_ms=50, observe=None):
    # by default observe an event no behavior emits, so the run lasts to the horizon
    observe = [(functions[-1].id, "unheard", "output")] if observe is None else observe
    steps = tuple(
        t.Step(id=f"s_{f}_{e}", chain="c", description="", observes=t.Observation(e, f, at)) for f, e, at in observe
    )
    chain = t.EventChain(id="c", title="c", view="white-box", steps=steps)
    comps = tuple(t.Component(c, "ecu") for c in sorted({f.component for f in functions}))
    return dataclasses.replace(
        baseline,
        functions=tuple(functions),
        links=tuple(links),
        components=comps,
        chains=(chain,),
        simulation=t.Simulation(1, 0, horizon_ms * MS),
    )


def jobs_of(log, name):
    return [(tm, inputs) for n, tm, inputs in log if n == name]


def test_reader_at_the_publication_instant_sees_the_value(baseline, echo_library):
    # src publishes at 10, 20, ... (activation + 10 ms); rd reads at the same instants
    m = model_of(
        baseline,
        [fn("src", "test.source", periodic(10), 10 * MS), fn("rd", "test.echo", periodic(10), 0, ["src"])],
        horizon_ms=35,
    )
    simulate_run(m, 0, 0)
    assert jobs_of(echo_library, "rd") == [(0, (None,)), (10 * MS, (0,)), (20 * MS, (10 * MS,)), (30 * MS, (20 * MS,))]


def test_zero_execution_publication_reaches_downstream_reader_at_the_same_instant(baseline, echo_library):
    # the reader is listed first, but activations at one instant run in data-flow order
    m = model_of(
        baseline,
        [fn("rd", "test.echo", periodic(10), 0, ["src"]), fn("src", "test.source", periodic(10), 0)],
        horizon_ms=15,
    )
    simulate_run(m, 0, 0)
    assert jobs_of(echo_library, "rd") == [(0, (0,)), (10 * MS, (10 * MS,))]
    assert plan_for(m).rank == (1, 0)


def test_last_is_best_keeps_the_newest_of_several_publications(baseline, echo_library):
    # src publishes every 2 ms, the reader reads every 10 ms: it sees only the newest
    m = model_of(
        baseline,
        [fn("src", "test.source", periodic(2), 1 * MS), fn("rd", "test.echo", periodic(10, 5), 0, ["src"])],
        horizon_ms=30,
    )
    simulate_run(m, 0, 0)
    # at 5 ms: published at 1, 3, 5 (activations 0, 2, 4) -> the one published at 5 ms
    assert jobs_of(echo_library, "rd")[:3] == [(5 * MS, (4 * MS,)), (15 * MS, (14 * MS,)), (25 * MS, (24 * MS,))]


def test_triggered_function_runs_once_per_arrival(baseline, echo_library):
    functions = [
        fn("src", "test.source", periodic(10, 3), 2 * MS),
        fn("trg", "test.echo", t.Triggered(), 1 * MS, ["src"]),
    ]
    simulate_run(model_of(baseline, functions, horizon_ms=40), 0, 0)
    assert jobs_of(echo_library, "trg") == [
        (5 * MS, (3 * MS,)),
        (15 * MS, (13 * MS,)),
        (25 * MS, (23 * MS,)),
        (35 * MS, (33 * MS,)),
    ]
    # the run ends once every observed step has occurred (first job: activation 5, output 6)
    echo_library.clear()
    m = model_of(
        baseline,
        functions,
        horizon_ms=40,
        observe=[("trg", "activation", "output"), ("trg", "output", "output"), ("trg", "echo", "activation")],
    )
    tr = simulate_run(m, 0, 0)
    assert len(jobs_of(echo_library, "trg")) == 1
    assert {k: r.time_ns for k, r in tr.steps.items()} == {
        "s_trg_activation": 5 * MS,
        "s_trg_output": 6 * MS,
        "s_trg_echo": 5 * MS,
    }


def test_an_input_that_does_not_trigger_only_updates_the_register(baseline, echo_library):
    # "pair" is triggered by "a" (every 10 ms from 3 ms); "b" (every 4 ms) only updates its second register
    functions = [
        fn("a", "test.source", periodic(10, 3)),
        fn("b", "test.source", periodic(4, 1)),
        fn("pair", "test.pair", t.Triggered(), 0, ["a", "b"]),
    ]
    for shortcuts in (True, False):
        echo_library.clear()
        plan = plan_for(model_of(baseline, functions, horizon_ms=30))
        run_row(plan, 0, 0, shortcuts)
        assert jobs_of(echo_library, "pair") == [
            (3 * MS, (3 * MS, 1 * MS)),
            (13 * MS, (13 * MS, 13 * MS)),
            (23 * MS, (23 * MS, 21 * MS)),
        ]


def test_an_input_that_does_not_trigger_over_a_latent_link_is_refused(baseline, echo_library):
    # the engine activates every triggered reader at the end of a link: refused rather than misread
    link = t.Link("l", "radar", "ecu", t.Fixed(1 * MS))
    m = model_of(
        baseline,
        [
            fn("a", "test.source", periodic(10)),
            fn("b", "test.source", periodic(4), component="radar"),
            fn("pair", "test.pair", t.Triggered(), 0, ["a", "b"]),
        ],
        links=[link],
    )
    with pytest.raises(SimulationError, match="does not trigger it"):
        simulate_run(m, 0, 0)


def test_link_latency_between_components_only(baseline, echo_library):
    link = t.Link("l", "radar", "ecu", t.Fixed(4 * MS))
    m = model_of(
        baseline,
        [
            fn("src", "test.source", periodic(10), 1 * MS, component="radar"),
            fn("far", "test.echo", t.Triggered(), 0, ["src"]),
            fn("near", "test.echo", t.Triggered(), 0, ["src"], component="radar"),
        ],
        links=[link],
        horizon_ms=12,
    )
    simulate_run(m, 0, 0)
    assert [tm for tm, _ in jobs_of(echo_library, "near")] == [1 * MS, 11 * MS]
    assert [tm for tm, _ in jobs_of(echo_library, "far")] == [5 * MS]


def test_random_latency_never_delivers_an_older_value_over_a_newer_one(baseline, echo_library):
    link = t.Link("l", "radar", "ecu", t.UniformTime(0, 20 * MS))
    m = model_of(
        baseline,
        [fn("src", "test.source", periodic(1), 0, component="radar"), fn("rd", "test.echo", periodic(1), 0, ["src"])],
        links=[link],
        horizon_ms=200,
    )
    simulate_run(m, 0, 3)
    seen = [inputs[0] for _, inputs in jobs_of(echo_library, "rd") if inputs[0] is not None]
    assert len(seen) > 150 and seen == sorted(seen) and len(set(seen)) < len(seen)


def test_cross_component_input_without_link_is_an_error(baseline, echo_library):
    m = model_of(
        baseline,
        [fn("src", "test.source", periodic(10), component="radar"), fn("rd", "test.echo", t.Triggered(), 0, ["src"])],
    )
    with pytest.raises(SimulationError, match="no link"):
        simulate_run(m, 0, 0)


def test_unknown_behavior_and_wrong_arity_are_errors(baseline):
    bad = dataclasses.replace(baseline, functions=(dataclasses.replace(baseline.functions[0], behavior="x.y"),))
    with pytest.raises(SimulationError, match="unknown behavior"):
        simulate_run(bad, 0, 0)
    bad = dataclasses.replace(
        baseline,
        functions=tuple(
            dataclasses.replace(f, inputs=()) if f.id == "object_detection" else f for f in baseline.functions
        ),
    )
    with pytest.raises(SimulationError, match="takes 1 input"):
        simulate_run(bad, 0, 0)


def test_horizon_steps_that_never_occur_are_reported_never(baseline):
    short = dataclasses.replace(baseline, simulation=t.Simulation(1, 0, 1_000 * MS))
    tr = simulate_run(short, 0, 4)
    assert set(tr.steps) == {s.id for s in baseline.steps}
    assert tr.steps["acquired"].time_ns != NEVER
    for sid in ("t2", "t3", "t4", "brake_onset", "standstill"):
        rec = tr.steps[sid]
        assert rec.time_ns == NEVER and np.isnan(rec.speed) and np.isnan(rec.gap)
    b = simulate(short, 20, 4, jobs=1)
    assert np.all(b.time("t4") == NEVER) and np.all(np.isnan(b.gap[:, b.col("t4")]))


def test_standstill_after_the_horizon_is_never(baseline):
    # brake onset ~1.4 s, standstill ~9.2 s: a 5 s horizon keeps onset, drops standstill
    short = dataclasses.replace(baseline, simulation=t.Simulation(1, 0, 5_000 * MS))
    tr = simulate_run(short, 0, 4)
    assert tr.steps["t2"].time_ns != NEVER and tr.steps["t3"].time_ns != NEVER and tr.steps["t4"].time_ns == NEVER


@pytest.mark.parametrize("variant", ["baseline", "baseline_20hz", "baseline_literal"])
def test_shortcuts_change_nothing_but_the_event_count(variant, request):
    model = request.getfixturevalue(variant)
    plan = plan_for(model)
    fewer = 0
    for i in range(120):
        fast, plain = run_row(plan, 5, i, True), run_row(plan, 5, i, False)
        assert fast[:2] == plain[:2]
        np.testing.assert_array_equal(np.array(fast[2:4]), np.array(plain[2:4]))
        fewer += fast[4] < plain[4]
    assert fewer == 120


def test_shortcuts_with_random_execution_times_and_latency(baseline):
    m = dataclasses.replace(
        baseline, links=tuple(dataclasses.replace(lk, latency=t.UniformTime(0, 3 * MS)) for lk in baseline.links)
    )
    m = dataclasses.replace(
        m,
        functions=tuple(
            dataclasses.replace(f, execution=t.UniformTime(1 * MS, 5 * MS))
            if f.id in ("object_detection", "collision_assessment")
            else f
            for f in m.functions
        ),
    )
    plan = plan_for(m)
    for i in range(60):
        fast, plain = run_row(plan, 6, i, True), run_row(plan, 6, i, False)
        assert fast[:4] == plain[:4]
    det = simulate(m, 200, 6, jobs=1)
    dt = det.time("detected") - det.time("acquired")
    assert dt.min() >= 1 * MS and dt.max() <= 5 * MS and len(set(dt.tolist())) > 100


def test_same_instant_chain_of_triggered_jobs_runs_in_data_flow_order(baseline, echo_library):
    # src -> a -> b (triggered, execution 0) and a periodic reader of b at the same
    # instants: every job at t runs upstream first, and rd sees b's value of t
    m = model_of(
        baseline,
        [
            fn("rd", "test.echo", periodic(10), 0, ["b"]),
            fn("b", "test.echo", t.Triggered(), 0, ["a"]),
            fn("a", "test.echo", t.Triggered(), 0, ["src"]),
            fn("src", "test.source", periodic(10), 0),
        ],
        horizon_ms=15,
    )
    simulate_run(m, 0, 0)
    assert [(name, tm) for name, tm, _ in echo_library] == [
        ("src", 0),
        ("a", 0),
        ("b", 0),
        ("rd", 0),
        ("src", 10 * MS),
        ("a", 10 * MS),
        ("b", 10 * MS),
        ("rd", 10 * MS),
    ]
    assert jobs_of(echo_library, "rd") == [(0, (0,)), (10 * MS, (10 * MS,))]
    echo_library.clear()
    run_row(plan_for(m), 0, 0, False)  # the plain path: the same jobs in the same order
    assert [(name, tm) for name, tm, _ in echo_library][:4] == [("src", 0), ("a", 0), ("b", 0), ("rd", 0)]


def test_a_value_arriving_without_latency_is_not_overwritten_by_an_older_one(baseline, echo_library, monkeypatch):
    # a random latency that is 0 this once: the value published at 1 ms arrives at once and
    # overtakes the one published at 0 (5 ms on the link); at 5 ms the older one is dropped
    import aebcheck.sim.run as run_module

    link = t.Link("l", "radar", "ecu", t.UniformTime(0, 20 * MS))
    scripted = iter([5 * MS, 0] + [50 * MS] * 10)
    monkeypatch.setattr(run_module, "_latency_sampler", lambda plan, seed, run: lambda k: next(scripted))
    m = model_of(
        baseline,
        [fn("src", "test.source", periodic(1), 0, component="radar"), fn("rd", "test.echo", periodic(1), 0, ["src"])],
        links=[link],
        horizon_ms=7,
    )
    simulate_run(m, 0, 0)
    assert jobs_of(echo_library, "rd") == [
        (0, (None,)),
        (1 * MS, (1 * MS,)),
        (2 * MS, (1 * MS,)),
        (3 * MS, (1 * MS,)),
        (4 * MS, (1 * MS,)),
        (5 * MS, (1 * MS,)),
        (6 * MS, (1 * MS,)),
        (7 * MS, (1 * MS,)),
    ]


def test_of_two_values_published_at_one_instant_the_later_one_wins_over_a_link(baseline, echo_library, monkeypatch):
    # two jobs of mid at 0 (one per arrival) publish (0, 1) and then (0, 2) over a link with a
    # random latency: 3 ms for the first, 0 for the second; the first, arriving at 3 ms, is the
    # older publication and is dropped, so rd reads (0, 2) at 5 ms
    import aebcheck.sim.run as run_module

    link = t.Link("l", "radar", "ecu", t.UniformTime(0, 20 * MS))
    scripted = iter([3 * MS, 0])
    monkeypatch.setattr(run_module, "_latency_sampler", lambda plan, seed, run: lambda k: next(scripted))
    m = model_of(
        baseline,
        [
            fn("s1", "test.source", periodic(10), 0, component="radar"),
            fn("s2", "test.source", periodic(10), 0, component="radar"),
            fn("mid", "test.tally", t.Triggered(), 0, ["s1", "s2"], component="radar"),
            fn("rd", "test.echo", periodic(10, 5), 0, ["mid"]),
        ],
        links=[link],
        horizon_ms=7,
    )
    simulate_run(m, 0, 0)
    assert jobs_of(echo_library, "rd") == [(5 * MS, ((0, 2),))]


def test_a_run_leaves_no_reference_cycle(baseline):
    # the engine and the behaviors reference each other during the run; released at its end,
    # a run's objects are freed at once, none is left for the garbage collector
    simulate_run(baseline, 0, 0)
    gc.collect()
    gc.disable()
    try:
        simulate_run(baseline, 1, 0)
        assert gc.collect() == 0
    finally:
        gc.enable()


def test_a_triggered_activation_skipped_by_the_shortcut_still_counts_as_its_activation(baseline):
    # collision_assessment's first arrival has no effect (no TTR below the threshold yet),
    # so the shortcut path does not run it; its generic activation event is that arrival
    step = t.Step(
        id="assessment_activated",
        chain="ec_white_box",
        description="",
        observes=t.Observation("activation", "collision_assessment"),
    )
    chains = tuple(
        dataclasses.replace(c, steps=(*c.steps, step)) if c.id == "ec_white_box" else c for c in baseline.chains
    )
    m = dataclasses.replace(baseline, chains=chains)
    plan = plan_for(m)
    col = plan.step_ids.index("assessment_activated")
    for i in range(20):
        fast, plain = run_row(plan, 2, i, True), run_row(plan, 2, i, False)
        assert fast[1] == plain[1] and fast[1][col] == plain[1][plan.step_ids.index("predicted")]


def activated(model, fid, activation):
    """``model`` with function ``fid`` activated as given."""
    return dataclasses.replace(
        model,
        functions=tuple(dataclasses.replace(f, activation=activation) if f.id == fid else f for f in model.functions),
    )


def test_a_run_that_floods_the_queue_stops_with_an_error_naming_the_function(baseline, monkeypatch):
    import aebcheck.sim.engine as engine

    monkeypatch.setattr(engine, "MAX_EVENTS_PER_RUN", 20_000)
    monkeypatch.setattr(engine, "FLOOD_WINDOW", 1_000)
    # a 100 ns sensor: about 10^6 samples within the 100 ms of this horizon, the limit 2 * 10^4
    m = activated(baseline, "data_acquisition", t.Periodic(100, t.UniformTime(0, 99)))
    m = dataclasses.replace(m, simulation=t.Simulation(1, 0, 140 * MS))
    with pytest.raises(
        SimulationError,
        match=r"^run 3: function 'data_acquisition' floods the event queue: the run "
        r"exceeds the limit of 20,000 events per run .* every 100 ns",
    ):
        simulate_run(m, 3, 0)
    # the plain path runs every activation: the 10 us brake control floods it first
    m = activated(baseline, "brake_control", t.Periodic(10_000, t.Fixed(0)))
    with pytest.raises(SimulationError, match="function 'brake_control' floods"):
        run_row(plan_for(m), 0, 0, shortcuts=False)
    assert run_row(plan_for(m), 0, 0, shortcuts=True)[1]  # the shortcut path: brake control sleeps until asked
    # a run needing exactly the limit is fine, one more event is not
    needed = simulate_run(baseline, 0, 0).events
    monkeypatch.setattr(engine, "MAX_EVENTS_PER_RUN", needed)
    assert simulate_run(baseline, 0, 0).events == needed
    monkeypatch.setattr(engine, "MAX_EVENTS_PER_RUN", needed - 1)
    with pytest.raises(SimulationError, match="floods"):
        simulate_run(baseline, 0, 0)
