import dataclasses

import pytest

from aebcheck.analysis.analytic.derived import derive, processing_budgets

from analytic_helpers import periodic, with_function


def _q(model):
    return {q.symbol: q.value for q in derive(model)}


def test_paper_quantities(baseline):
    q = _q(baseline)
    assert q["s_stop"] == pytest.approx(121.44)
    assert q["t_stop"] == pytest.approx(7.8)
    assert q["t_proc"] == pytest.approx(0.5)
    assert q["s_proc"] == pytest.approx(15.0)
    assert q["r_g"] == pytest.approx(136.44)
    assert q["h_min"] == pytest.approx(0.09)
    assert q["d_w"] == pytest.approx(145.44)
    assert q["t_zone"] == pytest.approx(0.8)


def test_budgets_on_the_path_to_the_brake_request(baseline):
    ids, total = processing_budgets(baseline, "brake_requested")
    assert ids == ["ACQ-BUDGET", "DET-BUDGET", "TRJ-BUDGET", "COL-BUDGET"] and total == 500_000_000


def test_horizon_follows_the_architecture(baseline):
    slower = with_function(baseline, "brake_control", activation=periodic(20_000_000))
    assert _q(slower)["h_min"] == pytest.approx(0.10)
    fast = with_function(
        baseline,
        "trajectory_prediction",
        execution=dataclasses.replace(baseline.function("trajectory_prediction").execution, value_ns=20_000_000),
    )
    assert _q(fast)["h_min"] == pytest.approx(0.08)
