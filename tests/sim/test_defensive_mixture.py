"""The defensive mixture of importance sampling (``run --rare``'s final runs; Hesterberg 1995;
docs/statistics.md, "Defensive mixture"): a nominal run is the plain Monte Carlo's run, a tilted
one the tilt's; every run carries ``L = log(p/q)`` of its draws under the tilt's law, whichever
component drew it, and weighs ``1 / (alpha + (1 - alpha) e^-L) <= 1/alpha``."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.model import load_model
from aebcheck.model.loader import model_from_document
from aebcheck.sim import simulate
from aebcheck.sim.rare import (
    EDGES,
    NOMINAL,
    Tilt,
    execution_streams,
    mixture_nominal,
    part_factor,
    simulate_tilted,
    window_of,
)
from aebcheck.sim.run import plan_for
from tests.sim.execution_models import slow_prediction, wcet_tail

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"
SKEW = (0.4, 0.2, 0.1, 0.1, 0.05, 0.05, 0.05, 0.05)
#: a strong tilt of the detections (p in [0.3, 1) made much less likely) and skewed phases
TILT = Tilt(EDGES, (0.0,) * 3 + (4.0,) * 7, (SKEW,) * 3)


def baseline(hz: str = "10Hz"):
    return load_model(BASELINE, overrides={"functions.data_acquisition.activation.periodic.frequency": hz})


def test_a_run_is_nominal_when_its_own_uniform_is_below_alpha():
    flags = [mixture_nominal(5, i, 0.25) for i in range(4000)]
    assert abs(np.mean(flags) - 0.25) < 4 * math.sqrt(0.25 * 0.75 / 4000)
    assert not any(mixture_nominal(5, i, 0.0) for i in range(100))  # no word drawn, none nominal
    # the same uniform for every alpha: a run nominal at 0.1 is nominal at 0.25
    assert all(b for a, b in zip([mixture_nominal(5, i, 0.1) for i in range(4000)], flags, strict=True) if a)


def test_nominal_runs_are_the_plain_monte_carlos_and_tilted_runs_the_tilts():
    model = baseline()
    mixed = simulate_tilted(model, 400, 7, TILT, jobs=1, alpha=0.3)
    tilted = simulate_tilted(model, 400, 7, TILT, jobs=1)
    plain = simulate(model, 400, 7, jobs=1)
    nominal = mixed.nominal
    assert 60 < nominal.sum() < 180 and not tilted.nominal.any() and mixed.alpha == 0.3
    assert np.array_equal(mixed.batch.times[nominal], plain.times[nominal])
    assert not np.array_equal(tilted.batch.times[nominal], plain.times[nominal])  # the tilt does bias them
    assert np.array_equal(mixed.batch.times[~nominal], tilted.batch.times[~nominal])
    assert np.array_equal(mixed.log_weight[~nominal], tilted.log_weight[~nominal])


def test_a_nominal_runs_log_ratio_is_that_of_its_draws_under_the_tilt():
    model = baseline()
    wb = simulate_tilted(model, 300, 3, TILT, jobs=1, alpha=0.5)
    ranges = [(lo, hi) for _, lo, hi in plan_for(model).random_phases]
    for k in np.flatnonzero(wb.nominal):
        p, hit = wb.p[wb.offsets[k] : wb.offsets[k + 1]], wb.hit[wb.offsets[k] : wb.offsets[k + 1]]
        assert hit.sum() <= 1 and (hit.sum() == 0 or hit[-1])  # accounted up to the first success, as tilted
        q = np.array([TILT.biased(float(x)) for x in p])
        bern = float(np.sum(np.where(hit, np.log(p / q), np.log1p(-p) - np.log1p(-q))))
        phase = sum(part_factor(SKEW, lo, hi, int(b)) for (lo, hi), b in zip(ranges, wb.parts[k], strict=True))
        assert wb.log_weight[k] == pytest.approx(bern + phase, rel=1e-9, abs=1e-9)


def _check_weights(wb, violated, exact: float, alpha: float) -> None:
    w = wb.weights()
    assert w.max() <= (1 / alpha) * (1 + 1e-12) and w.min() > 0  # bounded, whichever component drew the run
    assert abs(w.mean() - 1.0) < 5 * w.std() / math.sqrt(w.size)  # E_m[p/m] = 1
    y = np.where(violated, w, 0.0)
    assert abs(y.mean() - exact) < 4 * y.std() / math.sqrt(y.size)  # unbiased


def test_the_weights_are_bounded_by_one_over_alpha_and_unbiased():
    model = baseline()
    wb = simulate_tilted(model, 4000, 8, TILT, jobs=1, alpha=0.1)
    assert np.exp(wb.log_weight).max() > 10  # the tilt alone weighs some runs above 1/alpha
    from aebcheck.analysis.analytic import evaluate_analytically

    exact = evaluate_analytically(model, only={"ECREQ-2"}).constraint("ECREQ-2").probability
    assert exact is not None
    _check_weights(wb, evaluate_model(model, wb.batch)["ECREQ-2"].violated, float(exact.value), 0.1)


def test_an_empirical_time_is_weighed_under_the_tilt_in_a_nominal_run():
    model = model_from_document(wcet_tail(0.01))
    ((key, _, _),) = execution_streams(plan_for(model))
    law = (0.6, 0.4)
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, law),), window_of(model, "acquired", "detected"))
    wb = simulate_tilted(model, 3000, 6, tilt, jobs=1, alpha=0.2)
    nominal = wb.nominal
    cats = wb.exec_cat  # one job in the window per run (test_tilted_execution.py)
    assert abs(cats[nominal].mean() - 0.01) < 0.02 and abs(cats[~nominal].mean() - 0.4) < 0.04
    expected = np.log(np.array([0.99, 0.01])[cats] / np.array(law)[cats])
    assert np.allclose(wb.log_weight, expected, rtol=1e-12)  # the same factor in both components
    violated = evaluate_model(model, wb.batch)["ECREQ-3"].violated
    assert np.array_equal(violated, cats == 1)
    _check_weights(wb, violated, 0.01, 0.2)


def test_a_uniform_time_keeps_its_plain_value_in_a_nominal_run():
    model = model_from_document(slow_prediction())
    ((key, dist, _),) = execution_streams(plan_for(model))
    skew = (0.02, 0.03, 0.05, 0.1, 0.1, 0.2, 0.2, 0.3)
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, skew),), window_of(model, "tracking", "predicted"))
    wb = simulate_tilted(model, 2000, 8, tilt, jobs=1, alpha=0.3)
    plain = simulate(model, 2000, 8, jobs=1)
    assert np.array_equal(wb.batch.times[wb.nominal], plain.times[wb.nominal])
    lo, hi = dist.min_ns, dist.max_ns
    assert np.allclose(wb.log_weight, [part_factor(skew, lo, hi, int(c)) for c in wb.exec_cat], rtol=1e-12)
    violated = evaluate_model(model, wb.batch)["TRJ-BUDGET"].violated
    _check_weights(wb, violated, 1e7 / (2e7 + 1), 0.3)


def test_a_value_the_tilt_never_draws_weighs_one_over_alpha():
    model = model_from_document(wcet_tail(0.5))
    plan = plan_for(model)
    ((key, _, _),) = execution_streams(plan)
    tilt = Tilt(EDGES, NOMINAL.thetas, (), ((key, (1.0, 0.0)),), window_of(model, "acquired", "detected"))
    wb = simulate_tilted(model, 400, 2, tilt, jobs=1, alpha=0.25)
    slow = wb.exec_cat == 1
    assert slow.any() and np.all(wb.nominal[slow])  # only nominal runs draw the slow value
    assert np.all(np.isinf(wb.log_weight[slow])) and np.allclose(wb.weights()[slow], 4.0)


def test_the_mixture_is_identical_for_any_chunking():
    model = baseline("40Hz")
    one = simulate_tilted(model, 240, 2, TILT, jobs=1, alpha=0.1)
    many = simulate_tilted(model, 240, 2, TILT, jobs=1, chunk_size=7, alpha=0.1)
    assert np.array_equal(one.nominal, many.nominal) and np.array_equal(one.batch.times, many.batch.times)
    assert np.array_equal(one.log_weight, many.log_weight) and np.array_equal(one.weights(), many.weights())
