"""Importance sampling of execution times (``run --rare``; docs/statistics.md, "Importance
sampling"): the window rule, the plain draws kept outside it, the likelihood ratios of a
uniform time (engine path) and of an empirical one (a runnable on a core)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.model.loader import model_from_document
from aebcheck.sim import simulate
from aebcheck.sim.rare import (
    EDGES,
    NOMINAL,
    WINDOW_JOBS,
    ExecutionDraws,
    Tilt,
    Window,
    execution_streams,
    simulate_tilted,
    window_of,
)
from aebcheck.sim.run import plan_for
from aebcheck.sim.trace import NEVER
from tests.sim.execution_models import baseline_doc, slow_prediction, wcet_tail

MS = 1_000_000


def columns(model, *steps):
    plan = plan_for(model)
    return [plan.step_source[plan.step_ids.index(s)] for s in steps]


def test_the_window_of_a_latency_requirement():
    model = model_from_document(wcet_tail(0.01))
    in_range, acquired, detected = columns(model, "in_range", "acquired", "detected")
    # opens at the sensor's detection (data_acquisition, index 0, may make it once in range)
    assert window_of(model, "acquired", "detected") == Window(acquired, detected, 0, (in_range,))
    assert window_of(model, None, "detected") == Window(-1, detected)
    ((key, _, name),) = execution_streams(plan_for(model))
    assert key == (3, 1) and name == "object_detection"  # the runnable's stream (EXECUTION, f)
    assert execution_streams(plan_for(model_from_document(baseline_doc()))) == ()  # all fixed


class _Engine:
    """Stands in for a ResourceEngine: its step columns and its runnables' plain draws."""

    def __init__(self, n: int):
        self.times, self.job_t, self.plain = [NEVER] * n, 0, []

    def exec_time(self, f: int) -> int:
        raise AssertionError("no function of the engine path draws here")

    def exec_of(self, rn, t_now: int) -> int:
        self.plain.append(10 * MS + len(self.plain))  # the nominal stream's next value
        return self.plain[-1]


def test_jobs_outside_the_window_take_the_plain_draws():
    model = model_from_document(wcet_tail(0.01))
    plan = plan_for(model)
    in_range, acquired, detected = columns(model, "in_range", "acquired", "detected")
    ((key, _, _),) = execution_streams(plan)
    law = (0.3, 0.7)
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, law),), window_of(model, "acquired", "detected"))
    engine = _Engine(plan.columns)
    draws = ExecutionDraws(tilt, plan, 7, 3)
    draws.install(engine)
    rn = plan.resources.tasks[0].runnables[0]
    got = []

    def job(at: int) -> None:
        got.append(engine.exec_of(rn, at))

    job(50)  # before the object is in range
    engine.times[in_range] = 100
    job(150)  # in range, but object detection does not make `acquired`: not yet
    engine.times[acquired] = 200
    job(199)  # drawn before the acquisition's instant
    for at in range(200, 200 + WINDOW_JOBS + 2):  # the first WINDOW_JOBS in the window are biased
        job(at)
    engine.times[detected] = 300
    job(400)  # after the last step
    biased = list(range(3, 3 + WINDOW_JOBS))
    assert len(engine.plain) == len(got)  # the nominal stream draws every job: its later values stay put
    assert [g for k, g in enumerate(got) if k not in biased] == [
        p for k, p in enumerate(engine.plain) if k not in biased
    ]
    assert all(got[k] in (10 * MS, 40 * MS) for k in biased) and draws.slots == [0] * WINDOW_JOBS
    p = (0.99, 0.01)
    expected = sum(math.log(p[c] / law[c]) for c in draws.cats)
    assert draws.log_weight == pytest.approx(expected, rel=1e-12)
    assert [(10 * MS, 40 * MS)[c] for c in draws.cats] == [got[k] for k in biased]


def test_a_window_that_never_opens_changes_no_run():
    model = model_from_document(wcet_tail(0.2))
    ((key, _, _),) = execution_streams(plan_for(model))
    # from `detected` to `acquired`: acquired always comes first, so nothing is in it
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, (0.1, 0.9)),), window_of(model, "detected", "acquired"))
    wb = simulate_tilted(model, 300, 4, tilt, jobs=1)
    plain = simulate(model, 300, 4, jobs=1)
    assert np.array_equal(wb.batch.times, plain.times) and not wb.log_weight.any() and wb.exec_slot.size == 0


def _unbiased(y: np.ndarray, exact: float) -> bool:
    return abs(y.mean() - exact) < 4 * y.std() / math.sqrt(y.size)


def test_an_empirical_tilt_on_a_core_is_weighed_exactly():
    model = model_from_document(wcet_tail(0.01))
    ((key, _, _),) = execution_streams(plan_for(model))
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, (0.6, 0.4)),), window_of(model, "acquired", "detected"))
    wb = simulate_tilted(model, 3000, 6, tilt, jobs=1)
    assert np.array_equal(wb.exec_offsets[1:] - wb.exec_offsets[:-1], np.ones(3000))  # one job in the window
    assert abs(np.mean(wb.exec_cat) - 0.4) < 0.04  # biased as asked
    w = np.exp(wb.log_weight)
    assert _unbiased(w, 1.0)  # E_q[f/q] = 1
    violated = evaluate_model(model, wb.batch)["ECREQ-3"].violated
    assert np.array_equal(violated, wb.exec_cat == 1)  # violated exactly when the job is slow
    assert _unbiased(np.where(violated, w, 0.0), 0.01)


def test_a_uniform_tilt_of_a_function_is_weighed_exactly():
    model = model_from_document(slow_prediction())
    ((key, _, name),) = execution_streams(plan_for(model))
    assert key == (3, 2) and name == "trajectory_prediction"  # the engine's sampler, not a core's
    skew = (0.02, 0.03, 0.05, 0.1, 0.1, 0.2, 0.2, 0.3)  # longer times likelier
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, skew),), window_of(model, "tracking", "predicted"))
    wb = simulate_tilted(model, 3000, 8, tilt, jobs=1)
    # the job that makes `tracking` (at its activation) is the one biased: its time is drawn first
    assert wb.exec_slot.size == 3000
    w = np.exp(wb.log_weight)
    assert _unbiased(w, 1.0)
    violated = evaluate_model(model, wb.batch)["TRJ-BUDGET"].violated
    # P(execution > 30 ms) for a uniform integer-ns time on [20 ms, 40 ms]: 10^7 of 2 10^7 + 1 values
    assert _unbiased(np.where(violated, w, 0.0), 1e7 / (2e7 + 1))
    assert abs(violated.mean() - 0.8) < 0.03  # parts 5..8 of the range (above 30 ms) drawn with 0.8


def test_the_biased_runs_are_identical_for_any_chunking():
    model = model_from_document(wcet_tail(0.01))
    ((key, _, _),) = execution_streams(plan_for(model))
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, (0.5, 0.5)),), window_of(model, "acquired", "detected"))
    one = simulate_tilted(model, 240, 2, tilt, jobs=1)
    many = simulate_tilted(model, 240, 2, tilt, jobs=1, chunk_size=7)
    assert np.array_equal(one.batch.times, many.batch.times) and np.array_equal(one.log_weight, many.log_weight)
    assert np.array_equal(one.exec_cat, many.exec_cat) and np.array_equal(one.exec_offsets, many.exec_offsets)
