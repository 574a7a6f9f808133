"""Importance sampling of execution times chosen by the cross-entropy method, on a model whose
violation probability is known in closed form (a WCET tail), and its coverage.

The model (``tests/sim/execution_models.py``, :func:`wcet_tail`): the baseline with object
detection a runnable on a core of its own, released by each sensor sample, executing 10 ms, or
40 ms with probability ``w``; ECREQ-3 asks ``t(detected) - t(acquired) <= 10 ms``. Derivation:
``acquired`` is the first successful detection's sample instant ``s`` (the sensor's execution
time is 0, so its value is published at ``s``); it releases the object-detection job at ``s``,
which starts at once (the core's previous job, released at least 100 ms earlier, finished
within 40 ms) and forwards the object at ``s + C``, ``C`` its execution time: ``detected - acquired
= C``, drawn independently of everything before it, so ``P(violation) = P(C = 40 ms) = w``
(the simulation checks it run by run: ``test_an_empirical_tilt_on_a_core_is_weighed_exactly``),
and a plain Monte Carlo agrees at ``w = 0.01``.

Coverage: ``w = 1e-5`` (limit 1e-4): the tilt of one cross-entropy run (500 pilot runs per
stage), then 100 independent replicates of 200 biased runs each (runs 200 r .. 200 r + 199 of
the final stage), as ``test_rare.py`` does for the baseline; the number of 95 % intervals that
contain ``w`` must have a lower-tail probability of at least 0.001 under Binomial(100, 0.95)
(87 or more)."""

from __future__ import annotations

import concurrent.futures as cf
import math
from pathlib import Path

import pytest

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.rare import (
    bias_of,
    importance_decision,
    importance_estimate,
    start_tilt,
)
from aebcheck.model import load_model
from aebcheck.model.loader import model_from_document
from aebcheck.sim import simulate
from aebcheck.sim.montecarlo import ignore_sigint
from aebcheck.sim.rare import NOMINAL
from tests.analysis.coverage import REPLICATES, coverage
from tests.sim.execution_models import wcet_tail

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"
W = 1e-5


@pytest.fixture(scope="module")
def pool():
    with cf.ProcessPoolExecutor(max_workers=2, initializer=ignore_sigint) as ex:
        yield ex


def test_a_model_with_fixed_execution_times_keeps_its_numbers():
    model = load_model(BASELINE, overrides={"functions.data_acquisition.activation.periodic.frequency": "40Hz"})
    assert start_tilt(model, "ECREQ-2") is NOMINAL  # nothing of the execution times is drawn or biased
    est = importance_estimate(model, "ECREQ-2", 9, 300, pilot=200, jobs=1, defensive=0.0)
    assert est is not None and not est.tilt.executions
    # the tilt alone: the numbers of the method before execution times could be biased (commit 297901a)
    assert est.estimate == 1.5366860505043883e-05 and est.hits == 198 and est.ess == 118.76300097383135
    # the defensive mixture (the default since h-dmx) draws the same tilt's runs but for the ~10 %
    # drawn nominally, which at 1.4e-5 practically never violate (so fewer hits): numbers re-derived
    # from this run, not the old ones; its interval [1.37e-5, 1.83e-5] still contains the exact
    # 1.443e-5 (the analytic value, test_rare.py)
    mixed = importance_estimate(model, "ECREQ-2", 9, 300, pilot=200, jobs=1)
    assert mixed is not None and mixed.tilt == est.tilt and mixed.defensive == 0.1
    assert mixed.estimate == 1.5968506465526507e-05 and mixed.hits == 186 and mixed.ess == 114.9524727663015
    assert mixed.interval[0] <= 1.4431325153185057e-05 <= mixed.interval[1]


def test_the_plain_monte_carlo_sees_the_closed_form_at_a_larger_rate(pool):
    model = model_from_document(wcet_tail(0.01))
    violated = evaluate_model(model, simulate(model, 6000, 4, executor=pool))["ECREQ-3"].violated
    assert abs(violated.mean() - 0.01) < 4 * math.sqrt(0.01 * 0.99 / violated.size)
    est = importance_estimate(model, "ECREQ-3", 4, 2000, pilot=500, executor=pool)
    assert est is not None and est.trustworthy and est.interval[0] <= 0.01 <= est.interval[1]


def test_identical_for_any_number_of_workers_and_executor(pool):
    model = model_from_document(wcet_tail(W))
    one = importance_estimate(model, "ECREQ-3", 9, 300, pilot=200, jobs=1)
    assert one is not None and one.tilt.executions
    ((_, law),) = one.tilt.executions  # each value at least a fifth of its nominal probability: p / q <= 5
    assert all(q >= p / 5 for q, p in zip(law, (1 - W, W), strict=True))
    assert one == importance_estimate(model, "ECREQ-3", 9, 300, pilot=200, executor=pool)
    with cf.ThreadPoolExecutor(max_workers=3) as threads:
        assert one == importance_estimate(model, "ECREQ-3", 9, 300, pilot=200, executor=threads)


def test_the_bias_names_the_execution_time_and_its_values():
    model = model_from_document(wcet_tail(W))
    bias = bias_of(start_tilt(model, "ECREQ-3"), (), model)
    assert bias == {"execution object_detection value 10 ms": 0.99999, "execution object_detection value 40 ms": 1e-05}
    mixed = bias_of(start_tilt(model, "ECREQ-3"), (), model, 0.1)
    assert mixed == {"defensive mixture nominal share": 0.1, **bias}


def test_intervals_cover_a_wcet_tail_and_the_old_method_cannot_decide(pool, capsys):
    model = model_from_document(wcet_tail(W))
    c = coverage(model, "ECREQ-3", W, pool)
    assert c.tolerated, f"{c.covered} of {REPLICATES} cover {W}"
    assert c.unbiased and c.relative < 0.25 and c.ess >= 30
    # the same budget (pilot stages of 500, 1000 final runs) decides by importance sampling ...
    decision, _ = importance_decision(model, "ECREQ-3", 11, 1000, pilot=500, executor=pool)
    assert decision is not None and decision.interval[1] < 1e-4 and decision.interval[0] <= W
    # ... while the method without execution-time bias sees no violation at all
    old = importance_estimate(model, "ECREQ-3", 11, 1000, pilot=500, executor=pool, executions=False)
    assert old is not None and not old.trustworthy and old.hits == 0
    with capsys.disabled():
        print(
            f"\nWCET tail {W:g}: {c.covered}/{REPLICATES} cover, mean |relative error| {c.relative:.3f}, "
            f"{c.stages} stages; decision {decision.estimate:.4g} [{decision.interval[0]:.3g}, "
            f"{decision.interval[1]:.3g}] ESS {decision.ess:.0f}; without execution bias {old.hits} of "
            f"{old.runs} violate"
        )
