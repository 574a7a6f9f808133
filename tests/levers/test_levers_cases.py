"""Sweeps and optimisation of a model with a test matrix: every point judged as ``run``
judges it (a Monte Carlo per case, the same runs and seed), compliant only when every
ECREQ and every case passes; reproducible for any number of workers; a model without
test cases keeps its documents."""

import json
from pathlib import Path

import jsonschema
import pytest

import aebcheck.levers.sweep as sweep_mod
from aebcheck.analysis.matrix import judge_cases
from aebcheck.levers.document import dumps, optimize_document, sweep_document
from aebcheck.levers.grid import parse_lever
from aebcheck.levers.optimize import candidates, optimize
from aebcheck.levers.sweep import run_sweep
from aebcheck.model import load_model
from aebcheck.sim import simulate

ROOT = Path(__file__).resolve().parents[2]
CASES = str(ROOT / "tests" / "data" / "cases" / "two_cases.yaml")
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
R_MAX = "functions.data_acquisition.params.r_max"
SCHEMA = json.loads((ROOT / "schemas" / "sweep.schema.json").read_text())


@pytest.fixture(scope="module")
def swept():
    return run_sweep(CASES, [parse_lever(f"{R_MAX}=110m,200m")], runs=120, seed=3, jobs=1)


def test_a_failing_case_alone_makes_the_configuration_fail(swept) -> None:
    at110, at200 = swept.results
    # the model's own ECREQs pass at both: the test case HIGH decides
    assert all(o.decision.verdict == "pass" for o in at110.outcomes if o.level == "ECREQ")
    assert [(c.id, c.verdict) for c in at110.cases] == [("LOW", "pass"), ("HIGH", "fail")]
    assert at110.failing_cases == ("HIGH",) and at110.verdict == "fail"
    assert at200.failing_cases == () and at200.verdict == "pass"
    assert [c.id for c in swept.test_cases] == ["LOW", "HIGH"]
    high = at110.cases[1]
    assert [o.id for o in high.outcomes] == ["ECREQ-NO-IMPACT", "ECREQ-2"]
    assert high.outcomes[0].decision.violations > 0


def test_each_case_is_judged_as_run_judges_it(swept) -> None:
    """The same numbers as ``aebcheck run``'s test matrix at that configuration: one
    Monte Carlo per case with the model's runs and seed (``judge_cases``)."""
    model = load_model(CASES, overrides={R_MAX: "110m"})
    expected = judge_cases(model, lambda variant, case: simulate(variant, 120, 3, jobs=1))
    got = swept.results[0].cases
    for want, case in zip(expected, got, strict=True):
        assert case.id == want.id and case.verdict == want.verdict
        assert [(o.id, o.decision.violations, o.decision.interval) for o in case.outcomes] == [
            (v.requirement, v.violations, v.interval) for v in want.requirements
        ]


def test_every_case_gets_the_seed_and_runs_of_the_configuration(monkeypatch) -> None:
    calls = []
    real = sweep_mod.simulate

    def spy(model, runs, seed, **kw):
        calls.append((model.scenario.ego_speed.value, runs, seed))
        return real(model, runs, seed, **kw)

    monkeypatch.setattr(sweep_mod, "simulate", spy)
    run_sweep(CASES, [parse_lever(f"{R_MAX}=110m,200m")], runs=20, seed=11, jobs=1)
    # per configuration: the model (20 m/s), then LOW (20 m/s) and HIGH (30 m/s)
    assert calls == [(20.0, 20, 11), (20.0, 20, 11), (30.0, 20, 11)] * 2


def test_sweep_json_has_the_matrix_and_the_same_bytes_for_any_workers(swept, monkeypatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    text = dumps(sweep_document(swept))
    again = run_sweep(CASES, [parse_lever(f"{R_MAX}=110m,200m")], runs=120, seed=3, jobs=2, chunk_size=25)
    assert dumps(sweep_document(again)) == text
    doc = json.loads(text)
    jsonschema.validate(doc, SCHEMA)
    assert [c["id"] for c in doc["test_cases"]] == ["LOW", "HIGH"]
    assert doc["test_cases"][1]["requirements"] == ["ECREQ-NO-IMPACT", "ECREQ-2"]
    first, second = doc["configurations"]
    assert first["verdict"] == "fail" and first["failing_test_cases"] == ["HIGH"]
    assert second["verdict"] == "pass" and second["failing_test_cases"] == []
    high = first["test_cases"][1]
    assert high["id"] == "HIGH" and high["verdict"] == "fail"
    assert [d["id"] for d in high["requirements"]] == ["ECREQ-NO-IMPACT", "ECREQ-2"]


def test_a_model_without_test_cases_gets_no_matrix_keys(monkeypatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    sweep = run_sweep(BASELINE, [parse_lever("functions.data_acquisition.params.r_g=136.44m")], runs=50, seed=1, jobs=1)
    doc = sweep_document(sweep)
    assert list(doc) == [
        "format",
        "kind",
        "tool",
        "created",
        "model",
        "seed",
        "common_random_numbers",
        "runs",
        "levers",
        "requirements",
        "configurations",
    ]
    assert list(doc["configurations"][0]) == ["index", "values", "model_sha256", "runs", "verdict", "requirements"]
    assert sweep.results[0].cases == () and sweep.test_cases == ()


def test_optimize_finds_where_every_case_passes(monkeypatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    values = candidates("110m..200m", "30m")  # 110, 140, 170, 200 m
    opt = optimize(CASES, R_MAX, values, goal="min", runs=120, max_runs=240, seed=3, jobs=1)
    # 140 m: the model's own ECREQs pass there, the test case HIGH does not
    assert opt.found is not None and opt.found.text == "170 m"
    assert opt.neighbour is not None and opt.neighbour.text == "140 m"
    at140 = opt.evidence[1]
    assert all(o.decision.verdict == "pass" for o in at140.outcomes if o.level == "ECREQ")
    assert at140.failing_cases == ("HIGH",) and at140.verdict == "fail"
    assert "every ECREQ and every test case passes: 170 m" in opt.statement()
    doc = optimize_document(opt)
    jsonschema.validate(doc, SCHEMA)
    assert doc["test_cases"] == ["LOW", "HIGH"]
    by_value = {e["value"]: e for e in doc["evaluations"]}
    assert by_value["140 m"]["failing_test_cases"] == ["HIGH"]
    assert by_value["170 m"]["failing_test_cases"] == [] and by_value["170 m"]["verdict"] == "pass"
    again = optimize(CASES, R_MAX, values, goal="min", runs=120, max_runs=240, seed=3, jobs=2, chunk_size=30)
    assert dumps(optimize_document(again)) == dumps(doc)


def test_optimize_extends_the_runs_of_every_case(monkeypatch) -> None:
    """More runs at an inconclusive point simulate only the new runs, for the model and
    for each case's model alike."""
    calls = []
    real = sweep_mod.simulate

    def spy(model, runs, seed, **kw):
        calls.append((model.scenario.ego_speed.value, runs, kw.get("start", 0)))
        return real(model, runs, seed, **kw)

    monkeypatch.setattr(sweep_mod, "simulate", spy)
    values = candidates("140m..200m", "60m")
    opt = optimize(CASES, R_MAX, values, goal="min", runs=60, max_runs=120, seed=3, jobs=1)
    runs_at = [p.runs for p in opt.boundary.points]
    assert runs_at[0] == 60 and opt.found is not None
    assert 120 in runs_at  # an inconclusive point got more runs
    extended = [c for c in calls if c[2] > 0]
    # only runs 60..119, for the model (20 m/s) and its two cases (20 and 30 m/s) together
    assert extended and all(start == 60 and runs == 60 for _, runs, start in extended)
    assert sorted(speed for speed, _, _ in extended) == sorted([20.0, 20.0, 30.0] * (len(extended) // 3))


HIGH_SPEED = f"""extends: {BASELINE}
name: high_speed
requirements:
  ECREQ-NO-IMPACT:
    level: ECREQ
    title: Impact avoided
    text: No contact with the object.
    derives_from: [TREQ-1]
    constraint: {{kind: outcome, of: impact_speed, max: 0 km/h}}
    acceptance: {{max_violation_rate: 0.05, confidence: 0.95}}
test_cases:
  HIGH:
    title: Stationary object, faster than the sensor range was designed for
    paragraphs: [UN-R131 5.2.2]
    scenario: {{ego: {{speed: 33 m/s}}}}
    requirements: [ECREQ-NO-IMPACT]
"""
FREQ = "functions.data_acquisition.activation.periodic.frequency"


@pytest.mark.parametrize(("speed", "found"), [("33 m/s", "17 Hz"), ("34 m/s", None)])
def test_optimize_method_exact_judges_the_cases_by_their_monte_carlo(tmp_path, speed, found) -> None:
    """The exact bisection decides ECREQ-2 alone; the test case is judged at the found value
    (17 Hz). At 33 m/s it passes there; at 34 m/s it fails at every frequency, so the search
    is repeated with the Monte Carlo and, like the Monte Carlo search, finds nothing."""
    model = tmp_path / "high.yaml"
    model.write_text(HIGH_SPEED, encoding="utf-8")
    sets = {"test_cases.HIGH.scenario.ego.speed": speed}
    values = candidates("10Hz..20Hz", "1Hz")
    kw = dict(goal="min", runs=300, max_runs=600, seed=3, jobs=1, base_overrides=sets)
    seen = []
    exact = optimize(str(model), FREQ, values, method="exact", on_point=lambda v, r: seen.append((v.text, r)), **kw)
    assert (exact.found.text if exact.found else None) == found
    assert seen[0][1].runs == 0  # the exact probabilities bisect
    confirm = next(r for _, r in seen if r.runs > 0)  # then the Monte Carlo at the found value
    assert confirm.configuration.values[0][1].text == "17 Hz"
    assert [c.id for c in confirm.cases] == ["HIGH"] and confirm.verdict == ("pass" if found else "fail")
    if found is None:  # repeated with the Monte Carlo: the same search as method mc
        mc = optimize(str(model), FREQ, values, method="mc", **kw)
        assert mc.found is None and exact.boundary == mc.boundary
        assert "every ECREQ and every test case" in exact.statement()


def test_the_packaged_sweep_schema_is_the_committed_one() -> None:
    """``aebcheck schema --sweep|--optimize`` prints the packaged copy: it must hold the test
    matrix keys as schemas/ does."""
    packaged = ROOT / "aebcheck" / "data" / "sweep.schema.json"
    assert packaged.read_bytes() == (ROOT / "schemas" / "sweep.schema.json").read_bytes()
    assert "failing_test_cases" in SCHEMA["$defs"]
