"""Importance sampling (``run --rare``): likelihood ratios (detection draws and phases), the cross-entropy tilt, and the
coverage of its intervals on baseline variants whose exact probabilities are known.

Coverage (issue 13 item 3): the baseline with a 30, 40 and 50 Hz sensor (ECREQ-2 exact
2.3e-4, 1.4e-5, 9.1e-7); the tilt of one cross-entropy run per model (500 pilot runs per
stage), then 100 independent replicates of 200 biased runs each (runs 200 r .. 200 r + 199 of
the final stage: disjoint Philox counters, so as independent as 100 seeds, in one batch on
two workers). Each replicate's 95 % interval must contain the exact value; the number that
do is Binomial(100, 0.95) if the interval is exact, so the test accepts a count whose
lower-tail probability is at least 0.001 (87 or more; a false alarm once in about 1000 runs
of the suite). 20 000 biased runs per model: about 4 s each on 2 idle cores."""

from __future__ import annotations

import concurrent.futures as cf
import math
from pathlib import Path

import numpy as np
import pytest

from aebcheck.analysis.analytic import evaluate_analytically
from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.rare import (
    candidates,
    importance_decision,
    importance_estimate,
    weighted_interval,
)
from aebcheck.model import load_model
from aebcheck.sim import draws, simulate
from aebcheck.sim.montecarlo import ignore_sigint
from aebcheck.sim.rare import EDGES, NOMINAL, Tilt, simulate_tilted
from tests.analysis.coverage import REPLICATES, coverage

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"
FREQ = "functions.data_acquisition.activation.periodic.frequency"


def at(hz: str):
    return load_model(BASELINE, overrides={FREQ: hz})


def exact_of(model) -> float:
    p = evaluate_analytically(model, only={"ECREQ-2"}).constraint("ECREQ-2").probability
    assert p is not None
    return float(p.value)


@pytest.fixture(scope="module")
def pool():
    with cf.ProcessPoolExecutor(max_workers=2, initializer=ignore_sigint) as ex:
        yield ex


def test_bernoulli_is_next_below_p():
    a, b = draws.Stream(1, 2, draws.BEHAVIOR, 0).uniforms(), draws.Stream(1, 2, draws.BEHAVIOR, 0).uniforms()
    assert [a.bernoulli(0.4) for _ in range(40)] == [b.next() < 0.4 for _ in range(40)]


def test_a_nominal_tilt_is_the_plain_monte_carlo():
    model = at("10Hz")
    wb = simulate_tilted(model, 200, 5, NOMINAL, jobs=1)
    plain = simulate(model, 200, 5, jobs=1)
    assert np.array_equal(wb.batch.times, plain.times) and not wb.log_weight.any()
    assert wb.p.size > 0 and wb.offsets[-1] == wb.p.size


def test_likelihood_ratio_of_a_tilted_draw():
    tilt = Tilt(EDGES, (0.0,) * 3 + (2.0,) * 7)
    q = tilt.biased(0.5)
    assert q == pytest.approx(0.5 / (0.5 + 0.5 * math.e**2)) and tilt.biased(0.2) == 0.2
    # the weights' mean under the bias is 1 (E_q[f/q] = 1): over 4000 runs within 5 standard errors
    wb = simulate_tilted(at("10Hz"), 4000, 3, tilt, jobs=1)
    w = np.exp(wb.log_weight)
    assert abs(w.mean() - 1.0) < 5 * w.std() / math.sqrt(w.size)
    # only draws up to the first success are biased: at most one success per run
    assert all(wb.hit[a:b].sum() <= 1 for a, b in zip(wb.offsets[:-1], wb.offsets[1:], strict=True))


def test_weighted_interval():
    est, (lo, hi), ess = weighted_interval(np.array([0.0, 0.0, 2e-6, 0.0, 2e-6]), 0.95)
    assert est == pytest.approx(8e-7) and lo == 0.0 and hi > est and ess == pytest.approx(2.0)
    assert weighted_interval(np.zeros(10), 0.95) == (0.0, (0.0, 0.0), 0.0)


def test_identical_for_any_number_of_workers(pool):
    model = at("40Hz")
    one = importance_estimate(model, "ECREQ-2", 9, 300, pilot=200, jobs=1)
    two = importance_estimate(model, "ECREQ-2", 9, 300, pilot=200, executor=pool)
    assert one is not None and one == two


def test_not_rare_it_agrees_with_exact_and_plain_monte_carlo(pool):
    model = at("10Hz")  # 6.2 %: the plain Monte Carlo can see it too
    exact = exact_of(model)
    est = importance_estimate(model, "ECREQ-2", 4, 2000, pilot=500, executor=pool)
    assert est is not None and est.trustworthy
    lo, hi = est.interval
    assert lo <= exact <= hi and hi - lo < 0.2 * exact
    violated = evaluate_model(model, simulate(model, 4000, 4, executor=pool))["ECREQ-2"].violated
    rate, se = violated.mean(), math.sqrt(exact * (1 - exact) / violated.size)
    assert abs(est.estimate - rate) < 4 * math.hypot(se, (hi - lo) / 3.92)


@pytest.mark.parametrize("hz", ["30Hz", "40Hz", "50Hz"])
def test_intervals_cover_the_exact_value_at_their_confidence(hz, pool, capsys):
    exact = exact_of(at(hz))
    c = coverage(at(hz), "ECREQ-2", exact, pool)
    assert c.tolerated, f"{hz}: {c.covered} of {REPLICATES} cover {exact:.3g}"
    with capsys.disabled():
        print(f"\n{hz}: exact {exact:.4g}, {c.covered}/{REPLICATES} cover, mean |relative error| {c.relative:.3f}")
    assert c.unbiased  # the mean of all 20 000 weighted runs is within 4 standard errors of the exact value
    assert c.relative < 0.25  # each replicate of 200 runs: a quarter of the value or better on average
    assert c.ess >= 30  # every replicate is trustworthy by its ESS


def test_an_unreachable_violation_is_not_trusted_and_says_why():
    # a lead time of at least 100 ms is never violated: the bias finds nothing to learn from
    model = load_model(BASELINE, overrides={"requirements.ECREQ-2.constraint.min": "100 ms"})
    decision, note = importance_decision(model, "ECREQ-2", 3, 100, pilot=100, jobs=1)
    assert decision is None
    assert note.startswith("ECREQ-2: importance sampling not used: 0 violating of 100 biased runs")
    assert "the Monte Carlo decides" in note
    assert candidates(model, None, "mc") == ["ECREQ-2"]  # zero-tolerance ECREQ-1.x are not candidates
    analytic = evaluate_analytically(model)
    assert candidates(model, analytic, "auto") == []  # ECREQ-2 has an exact value


def test_a_phase_tilt_is_weighed_exactly():
    from aebcheck.sim.rare import PHASE_BINS, part_of, phase_part

    # parts tile the range; a value's part is found again
    assert [phase_part(0, 99, b) for b in (0, 7)] == [(0, 12), (87, 100)]
    assert all(part_of(0, 99, v) == b for b in range(PHASE_BINS) for v in range(*phase_part(0, 99, b)))
    model = at("10Hz")
    skew = (0.4, 0.2, 0.1, 0.1, 0.05, 0.05, 0.05, 0.05)  # every random phase pushed to its start
    n_phases = 3  # sensor, prediction, brake control
    tilt = Tilt(EDGES, NOMINAL.thetas, (skew,) * n_phases)
    wb = simulate_tilted(model, 6000, 8, tilt, jobs=1)
    assert wb.parts.shape == (6000, n_phases) and np.bincount(wb.parts[:, 0])[0] > 2000  # biased, as asked
    w = np.exp(wb.log_weight)
    assert abs(w.mean() - 1.0) < 5 * w.std() / math.sqrt(w.size)  # E_q[f/q] = 1
    y = np.where(evaluate_model(model, wb.batch)["ECREQ-2"].violated, w, 0.0)
    assert abs(y.mean() - exact_of(model)) < 4 * y.std() / math.sqrt(y.size)  # unbiased


def test_without_jobs_the_biased_runs_use_the_available_cores(monkeypatch):
    import aebcheck.sim.rare as rare

    made = []

    class Spy(cf.ThreadPoolExecutor):  # stands in for the process pool, recording its size
        def __init__(self, max_workers=None, initializer=None):
            made.append(max_workers)
            super().__init__(max_workers=max_workers)  # (signals are set in the main thread only)

    monkeypatch.setattr(rare, "available_cores", lambda: 3)
    monkeypatch.setattr(rare.cf, "ProcessPoolExecutor", Spy)
    wb = simulate_tilted(at("10Hz"), 300, 2, NOMINAL)
    assert made == [3] and wb.batch.runs == 300  # as simulate() does, not inline


def test_an_estimate_the_plain_runs_contradict_does_not_decide():
    from aebcheck.analysis.methods import IMPORTANCE, MethodDecision
    from aebcheck.analysis.rare import contradicted, crosschecked

    d = MethodDecision(IMPORTANCE, 0.056, (0.055, 0.057), "inconclusive", confidence=0.95, runs=4000, hits=3000)
    assert contradicted("ECREQ-2", d, 610, 10000) is None  # 6.1 %: [5.6 %, 6.6 %] overlaps it
    note = contradicted("ECREQ-2", d, 700, 10000)  # 7 %: [6.5 %, 7.5 %] does not
    assert note is not None and note.startswith("ECREQ-2: importance sampling not used: its interval [0.055, 0.057]")
    assert "(700 of 10000 runs, [0.0651, 0.0752] @95 %) do not overlap" in note and "the Monte Carlo decides" in note
    assert contradicted("ECREQ-2", d, 0, 10000) is not None  # no violation in 10 000 runs: below 0.055
    model = at("10Hz")  # 6.2 %
    batch = simulate(model, 400, 3, jobs=1)
    rare = MethodDecision(IMPORTANCE, 1e-6, (9e-7, 1.1e-6), "inconclusive", confidence=0.95)
    kept, notes = crosschecked(model, batch, {"ECREQ-2": rare})
    assert kept == {} and len(notes) == 1 and notes[0].startswith("ECREQ-2: importance sampling not used")
    fine = MethodDecision(IMPORTANCE, 0.062, (0.06, 0.064), "inconclusive", confidence=0.95)
    assert crosschecked(model, batch, {"ECREQ-2": fine}) == ({"ECREQ-2": fine}, [])
