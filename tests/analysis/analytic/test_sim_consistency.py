"""The two ways check each other: simulated rates within a Clopper-Pearson
interval of the exact probability, simulated latencies within the analytic bounds."""

import pytest

from aebcheck.analysis.analytic import evaluate_analytically
from aebcheck.analysis.assemble import CROSSCHECK_CONFIDENCE
from aebcheck.analysis.stats import clopper_pearson
from aebcheck.sim import simulate
from aebcheck.sim.trace import NEVER

RUNS = 3000


@pytest.fixture(scope="module", params=["baseline", "model20"])
def case(request):
    model = request.getfixturevalue(request.param)
    return model, evaluate_analytically(model), simulate(model, RUNS, 11, jobs=2)


def test_violation_rates_agree(case):
    _model, report, b = case
    t1, t2 = b.time("t1"), b.time("t2")
    lead_bad = (t1 == NEVER) | (t2 == NEVER) | (t2 - t1 < 800_000_000)
    acq = b.time("acquired")
    acq_bad = (acq == NEVER) | (acq - b.time("in_range") > 450_000_000)
    for rid, bad in (("ECREQ-2", lead_bad), ("DET-ERROR-RATE", acq_bad)):
        lo, hi = clopper_pearson(int(bad.sum()), b.runs, CROSSCHECK_CONFIDENCE)
        p = report.constraint(rid).probability.value
        assert lo <= p <= hi, (rid, p, bad.mean())


def test_simulated_latencies_within_bounds(case):
    _model, report, b = case
    for c in report.constraints:
        if c.best_ns is None:
            continue
        both = b.occurred(c.from_step) & b.occurred(c.to_step)
        lat = b.time(c.to_step)[both] - b.time(c.from_step)[both]
        assert lat.size > 0
        if c.basis == "given a timely detection":  # lateness only shortens the lead
            assert lat.max() < c.worst_ns
            continue
        assert lat.min() >= c.best_ns, c.requirement
        assert (lat.max() < c.worst_ns) if c.worst_is_supremum else (lat.max() <= c.worst_ns), c.requirement
