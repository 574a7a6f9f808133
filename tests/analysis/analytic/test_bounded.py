"""The analysis's work is bounded: each exact probability counts its points before it
starts and says "not computed: too large (N points > limit)" beyond exact.MAX_POINTS;
the bounds, the other probabilities, `analyze` and `run` carry on."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from aebcheck.analysis.analytic import AnalyticReport, evaluate_analytically, exact, not_computed, quadrature
from aebcheck.behaviors import truncated_exponential
from aebcheck.cli import app
from aebcheck.model import load_model

BASELINE = "models/aeb_highway_baseline.yaml"
FREQ = "functions.data_acquisition.activation.periodic.frequency"
S = quadrature.Sampler(
    period=0.1,
    v=30.0,
    profile=truncated_exponential.profile({"r_g": 136.44, "r_max": 160.44, "p_at_max": math.exp(-1.0)}),
)


def test_a_1_khz_sensor_gets_its_bounds_but_not_its_lateness_integrals():
    assert exact.MAX_POINTS <= 10**8  # the bound this test relies on
    report = evaluate_analytically(load_model(BASELINE, overrides={FREQ: "1 kHz"}))
    skipped = {c.requirement: c for c in report.constraints if exact.TOO_LARGE in c.note}
    assert set(skipped) == {"ECREQ-2", "WRN-BUDGET"}  # the lateness sums: ~1.5e9 points each
    for c in skipped.values():
        assert c.probability is None and c.best_ns is not None and c.worst_ns is not None
        assert f"points > {exact.MAX_POINTS:.3g})" in c.note
    assert report.constraint("DET-ERROR-RATE").probability is not None  # one value of F: cheap


def test_the_count_is_exact_and_made_before_any_work(baseline, monkeypatch):
    ref = exact.reference_chain(baseline)
    evaluated, counted = [0], []
    no_detection = quadrature.no_detection

    def spy(s, c, n=32):
        c = np.atleast_1d(c)
        evaluated[0] += c.size * int(quadrature.value_points(s, float(c.max()), n))
        return no_detection(s, c, n)

    monkeypatch.setattr(exact, "no_detection", spy)
    monkeypatch.setattr(exact, "_bounded", lambda points: counted.append((points, evaluated[0])))
    exact.warning_late(ref, 0.8)
    (_, before), (points, at_start) = counted  # the breaks' cost, then the integration's
    assert before == at_start == 0  # both counted before anything was integrated
    # every value of F counted exactly; the rest is g, one term per node and lateness
    assert evaluated[0] <= points <= 1.01 * evaluated[0]


def test_just_over_the_bound_it_is_not_computed(baseline, monkeypatch):
    ref = exact.reference_chain(baseline)
    monkeypatch.setattr(exact, "MAX_POINTS", 10**6)  # the baseline's lateness sums need ~1.3e6 and 1.9e6
    with pytest.raises(exact.TooLarge, match=r"not computed: too large \(1\.\d+e\+06 points > 1e\+06\)"):
        exact.warning_late(ref, 0.8)
    assert exact.acquisition_late(ref, 0.45).value == pytest.approx(0.0473, abs=1e-4)


def test_no_detection_stops_at_certain_detection_and_blocks_its_memory(monkeypatch):
    assert quadrature.sample_count(S, 1e9) == quadrature.sample_count(S, S.x_g + 2 * S.period) < 15
    c = np.array([-0.1, 0.05, 0.3, 0.7, 0.85])
    alone = quadrature.no_detection(S, c)
    # F = 0 from x_g + T on: a huge c costs nothing and changes no other value
    assert quadrature.no_detection(S, np.append(c, 1e9)).tolist() == [*alone.tolist(), 0.0]
    monkeypatch.setattr(quadrature, "BLOCK_ELEMENTS", 200)  # one value of c, a few samples at a time
    np.testing.assert_allclose(quadrature.no_detection(S, c), alone, rtol=1e-13, atol=0)


def test_analyze_and_run_say_what_was_not_computed_and_carry_on(monkeypatch, tmp_path):
    monkeypatch.setattr(exact, "MAX_POINTS", 10**6)
    res = CliRunner().invoke(app, ["analyze", BASELINE, "--json", str(tmp_path / "a.json")], env={"COLUMNS": "250"})
    assert res.exit_code == 0, res.output
    assert "ECREQ-2: exact probability not computed: too large (1.29e+06 points > 1e+06)" in res.output
    data = AnalyticReport.from_dict(json.loads((tmp_path / "a.json").read_text()))
    assert not_computed(data) == [
        "ECREQ-2: exact probability not computed: too large (1.29e+06 points > 1e+06)",
        "WRN-BUDGET: exact probability not computed: too large (1.94e+06 points > 1e+06)",
    ]
    res = CliRunner().invoke(
        app,
        ["run", BASELINE, "--runs", "300", "--jobs", "1", "-q", "--json", str(tmp_path / "r.json")],
        env={"SOURCE_DATE_EPOCH": "1759276800"},
    )
    assert res.exit_code == 1, res.output  # the baseline fails ECREQ-2, as always
    assert "note: analytic evaluation: ECREQ-2: exact probability not computed: too large" in res.stderr
    results = json.loads((tmp_path / "r.json").read_text())
    assert not_computed(AnalyticReport.from_dict(results["analytic"])) == not_computed(data)
    assert [x["requirement"] for x in results["crosscheck"]] == ["ACQ-BUDGET", "DET-ERROR-RATE"]
