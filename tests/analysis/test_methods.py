"""Which evidence decides (``run --method``): the exact probability +- its error bound,
the Monte Carlo's statistics kept beside it, and mc leaving results.json as before."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from aebcheck.analysis import Results, judge
from aebcheck.analysis.assemble import analytic_data
from aebcheck.analysis.methods import exact_decision, interval_verdict, overruled
from aebcheck.model import load_model
from aebcheck.sim import simulate

MODELS = Path(__file__).resolve().parents[2] / "models"

HZ50 = {"functions.data_acquisition.activation.periodic.frequency": "50Hz"}


@pytest.mark.parametrize(
    ("interval", "limit", "verdict"),
    [
        ((0.001, 0.002), 0.01, "pass"),
        ((0.001, 0.01), 0.01, "pass"),  # at the limit passes, as upper <= m
        ((0.011, 0.02), 0.01, "fail"),
        ((0.009, 0.011), 0.01, "inconclusive"),
        ((0.0, 1e-15), 0.0, "pass"),  # zero tolerance: 0 within the interval passes
        ((1e-9, 2e-9), 0.0, "fail"),
    ],
)
def test_interval_verdict(interval, limit, verdict):
    assert interval_verdict(interval, limit) == verdict


def test_exact_decision_is_value_plus_minus_bound_clipped():
    d = exact_decision(1e-16, 1e-15, "pass")
    assert d.interval == (0.0, 1e-16 + 1e-15) and d.estimate == 1e-16 and d.monte_carlo == "pass"
    assert exact_decision(0.5, 0.1, "fail").interval == (0.4, 0.6)


@pytest.fixture(scope="module")
def hz50():
    model = load_model(
        MODELS / "aeb_highway_baseline.yaml",
        overrides={**HZ50, "requirements.ECREQ-2.acceptance.max_violation_rate": "1e-6"},
    )
    return model, simulate(model, 600, 7, jobs=1), analytic_data(model)


def _entry(results, rid):
    return next(e for e in (*results.requirements, *results.budgets) if e.id == rid)


def test_exact_decides_what_the_monte_carlo_cannot(hz50):
    model, batch, analytic = hz50
    mc = judge(model, batch, seed=7, analytic=analytic, created="2025-10-01T00:00:00Z", method="mc")
    ex = judge(model, batch, seed=7, analytic=analytic, created="2025-10-01T00:00:00Z", method="exact")
    # 0 violations in 600 runs cannot show a rate below 1e-6; the exact 9.05e-7 can
    assert _entry(mc, "ECREQ-2").verdict == "inconclusive" and _entry(mc, "ECREQ-2").decision is None
    e = _entry(ex, "ECREQ-2")
    assert e.verdict == "pass" and e.decision is not None and e.decision.method == "exact"
    assert 8.9e-7 < e.decision.estimate < 9.2e-7 and e.decision.monte_carlo == "inconclusive"
    lo, hi = e.decision.interval
    assert lo == e.decision.estimate - e.decision.error_bound and hi == e.decision.estimate + e.decision.error_bound
    # the Monte Carlo's statistics stay the entry's own (the cross-check)
    assert (e.violations, e.runs, e.interval) == (_entry(mc, "ECREQ-2").violations, 600, _entry(mc, "ECREQ-2").interval)
    assert e.runs_to_decide is None  # decided
    assert ex.compliant() and not mc.compliant()
    assert [p.verdict for p in ex.paragraphs] == ["complies", "complies"]
    # requirements without an exact value keep the Monte Carlo's verdict and no decision
    assert _entry(ex, "ECREQ-1.2").decision is None and _entry(ex, "DET-BUDGET").decision is None


def test_auto_lets_the_exact_value_decide_where_the_monte_carlo_cannot(hz50):
    """The default ``auto``: a ``decision`` exactly where the Monte Carlo is inconclusive and
    the exact value decides (ECREQ-2 at 600 runs); every conclusive Monte Carlo verdict is
    kept, so a model the Monte Carlo decides keeps its results (tests/test_regenerate.py)."""
    model, batch, analytic = hz50
    opts = {"seed": 7, "analytic": analytic, "created": "2025-10-01T00:00:00Z"}
    auto, ex, mc = (judge(model, batch, **opts, method=m) for m in ("auto", "exact", "mc"))
    assert judge(model, batch, **opts) == auto  # auto is the default
    assert all(c.agrees for c in auto.crosscheck) and len(auto.crosscheck) == 4
    entries = lambda r: (*r.requirements, *r.budgets)  # noqa: E731
    decided = {e.id for e in entries(auto) if e.decision is not None}
    assert decided == {e.id for e in entries(mc) if e.verdict == "inconclusive"} & {
        e.id for e in entries(ex) if e.decision is not None
    }
    assert decided == {"ECREQ-2"}
    for a, e, m in zip(entries(auto), entries(ex), entries(mc), strict=True):
        assert a.verdict == (e.verdict if a.id in decided else m.verdict)
    data = json.loads(auto.to_json())  # the default writes neither key
    assert "method" not in data and "rare" not in data


def test_auto_keeps_a_zero_tolerance_the_runs_did_not_violate_and_exact_fails_it(hz50):
    """ACQ-BUDGET (zero tolerance) at 50 Hz: no violation in 600 runs, the exact 1.8e-7:
    the count passes it, ``auto`` keeps that (:func:`overruled` names the exact verdict),
    ``exact`` fails it."""
    model, batch, analytic = hz50
    opts = {"seed": 7, "analytic": analytic, "created": "2025-10-01T00:00:00Z"}
    auto, ex = judge(model, batch, **opts), judge(model, batch, **opts, method="exact")
    a, e = _entry(auto, "ACQ-BUDGET"), _entry(ex, "ACQ-BUDGET")
    assert a.verdict == "pass" and a.decision is None and a.violations == 0 and a.max_violation_rate == 0
    assert e.verdict == "fail" and e.decision is not None and e.decision.monte_carlo == "pass"
    c = next(c for c in auto.crosscheck if c.requirement == "ACQ-BUDGET")
    assert 1.7e-7 < c.exact < 1.9e-7
    assert overruled(a.verdict, c.exact, c.error_bound, 0.0) == "fail"
    assert overruled("pass", 1e-3, 1e-15, 1e-2) is None and overruled("inconclusive", 0.5, 0.0, 0.1) is None


def test_only_what_another_method_decided_adds_keys_and_they_round_trip(hz50):
    model, batch, analytic = hz50
    opts = {"seed": 7, "analytic": analytic, "created": "2025-10-01T00:00:00Z"}
    assert json.loads(judge(model, batch, **opts, method="mc").to_json())["method"] == "mc"
    for method in ("auto", "exact"):
        r = judge(model, batch, **opts, method=method)
        text = r.to_json()
        assert json.loads(text).get("method") == (None if method == "auto" else method)
        back = Results.from_json(text)  # schema and checks accept it, and nothing is lost
        assert back == r and back.to_json() == text


def test_auto_falls_back_to_the_monte_carlo_when_the_crosscheck_disagrees(hz50):
    model, batch, analytic = hz50
    row = analytic.constraint("ECREQ-2")
    assert row.probability is not None
    wrong = dataclasses.replace(row, probability=dataclasses.replace(row.probability, value=0.5))
    bad = dataclasses.replace(analytic, constraints=tuple(wrong if c is row else c for c in analytic.constraints))
    auto = judge(model, batch, seed=7, analytic=bad, created="2025-10-01T00:00:00Z", method="auto")
    exact = judge(model, batch, seed=7, analytic=bad, created="2025-10-01T00:00:00Z", method="exact")
    assert _entry(auto, "ECREQ-2").decision is None and _entry(auto, "ECREQ-2").verdict == "inconclusive"
    assert _entry(exact, "ECREQ-2").verdict == "fail"  # exact trusts the integration; the cross-check says ERROR
    assert not next(c for c in exact.crosscheck if c.requirement == "ECREQ-2").agrees


def test_an_exact_value_at_its_limit_leaves_the_verdict_to_the_monte_carlo(hz50):
    _, batch, analytic = hz50
    p = analytic.constraint("ECREQ-2").probability
    assert p is not None
    at_limit = load_model(
        MODELS / "aeb_highway_baseline.yaml",
        overrides={**HZ50, "requirements.ECREQ-2.acceptance.max_violation_rate": repr(p.value)},
    )
    r = judge(at_limit, batch, seed=7, analytic=analytic, created="2025-10-01T00:00:00Z", method="exact")
    e = _entry(r, "ECREQ-2")
    assert e.decision is None and e.verdict == "inconclusive" and e.runs_to_decide is not None
