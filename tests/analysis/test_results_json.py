"""Results: analysis of a synthetic baseline batch, lossless JSON, schema, timestamps."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import jsonschema
import pytest

from aebcheck.analysis import CreatedError, Results, ResultsError, created_timestamp, judge
from aebcheck.sim.trace import NEVER

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "schemas" / "results.schema.json"
PACKAGED = ROOT / "aebcheck" / "data" / "results.schema.json"
CREATED = "2025-10-01T00:00:00Z"


@pytest.fixture
def results(baseline, baseline_runs) -> Results:
    return judge(baseline, baseline_runs, seed=11, created=CREATED)


def test_baseline_shape_verdicts_and_root_cause(results, baseline_runs):
    reqs = {r.id: r for r in results.requirements}
    assert list(reqs) == ["ECREQ-1.1", "ECREQ-1.2", "ECREQ-2"]
    assert [b.id for b in results.budgets][:2] == ["WRN-BUDGET", "ACQ-BUDGET"]
    late = int((baseline_runs.time("acquired") > 430_000_000).sum())
    assert reqs["ECREQ-2"].violations == late and reqs["ECREQ-2"].verdict == "fail"
    assert reqs["ECREQ-1.1"].verdict == "pass" == reqs["ECREQ-1.2"].verdict
    assert reqs["ECREQ-2"].constraint.formal == "t2 - t1 >= 800 ms"
    assert reqs["ECREQ-2"].quantity.unit == "ms" and reqs["ECREQ-2"].derives_from == ("TREQ-2",)
    top = next(rc for rc in results.root_causes if rc.requirement == "ECREQ-2")
    assert top.budget == "ACQ-BUDGET" and top.p_budget_given_no_violation == 0.0
    assert {rc.requirement for rc in results.root_causes} == {"ECREQ-2"}  # passing ones get none
    paragraphs = {p.id: p.verdict for p in results.paragraphs}
    assert paragraphs == {"UN-R131 5.2.1.1": "does-not-comply", "UN-R131 5.2.2": "complies"}
    assert {t.id: t.verdict for t in results.trace}["TREQ-1"] == "complies"
    assert not results.compliant() and not results.compliant(allow_inconclusive=True)


def test_json_round_trip_is_exact(results):
    text = results.to_json()
    back = Results.from_json(text)
    assert back == results
    assert back.to_json() == text
    assert isinstance(back.requirements[0].interval, tuple)


def test_json_validates_against_the_schema(results):
    schema = json.loads(SCHEMA.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(json.loads(results.to_json()))


def test_packaged_schema_is_the_published_one():
    assert PACKAGED.read_bytes() == SCHEMA.read_bytes()


def test_json_is_deterministic_and_carries_the_snapshot(baseline, baseline_runs, results):
    again = judge(baseline, baseline_runs, seed=11, created=CREATED)
    assert again.to_json() == results.to_json()
    data = json.loads(results.to_json())
    assert data["format"] == 1 and data["tool"]["name"] == "aebcheck"
    assert data["model"]["document"]["requirements"]["ECREQ-2"]["constraint"]["min"] == "800 ms"
    assert data["created"] == CREATED and data["partial"] is False


def test_missing_runs_give_valid_json_without_nan(baseline, baseline_runs):
    times = baseline_runs.times.copy()
    times[:5, baseline_runs.col("standstill")] = NEVER
    times[:5, baseline_runs.col("t4")] = NEVER
    times[5:, :] = NEVER  # everything else never happened
    broken = dataclasses.replace(baseline_runs, times=times)
    r = judge(baseline, broken, seed=1, created=CREATED, runs_requested=5000, partial=True)
    text = r.to_json()  # allow_nan=False would raise on NaN/inf
    assert Results.from_json(text) == r
    jsonschema.validate(json.loads(text), json.loads(SCHEMA.read_text(encoding="utf-8")))
    reqs = {x.id: x for x in r.requirements}
    assert reqs["ECREQ-2"].missing == 1995 and reqs["ECREQ-2"].summary.count == 5
    assert reqs["ECREQ-1.2"].missing == 2000 == reqs["ECREQ-1.2"].violations
    assert reqs["ECREQ-1.2"].summary.count == 0 and reqs["ECREQ-1.2"].histogram.edges == ()
    acq = next(b for b in r.budgets if b.id == "DET-ERROR-RATE")
    assert acq.missing == 1995  # no in_range at all: neither value nor +inf
    assert r.partial and r.runs_requested == 5000


def test_from_json_rejects_other_documents(results):
    with pytest.raises(ResultsError, match="not JSON"):
        Results.from_json("{")
    with pytest.raises(ResultsError, match="format"):
        Results.from_json('{"format": 2}')
    with pytest.raises(ResultsError, match="format"):
        Results.from_json("[]")
    data = json.loads(results.to_json())
    del data["requirements"][0]["verdict"]
    with pytest.raises(ResultsError, match=r"^/requirements/0: missing key 'verdict'$"):
        Results.from_dict(data)
    data = json.loads(results.to_json())
    data["surprise"] = 1
    with pytest.raises(ResultsError, match=r"^unknown key 'surprise'$"):
        Results.from_dict(data)


def test_from_json_rejects_a_constraint_kind_it_cannot_show(results):
    data = json.loads(results.to_json())
    data["requirements"][0]["constraint"]["kind"] = "latncy"
    with pytest.raises(
        ResultsError,
        match=r"^/requirements/0/constraint/kind: unknown constraint kind 'latncy'; "
        r"did you mean 'latency'\?",
    ):
        Results.from_dict(data)


def test_created_timestamp():
    assert created_timestamp({"SOURCE_DATE_EPOCH": "0"}) == "1970-01-01T00:00:00Z"
    assert created_timestamp({"SOURCE_DATE_EPOCH": "1759276800"}) == "2025-10-01T00:00:00Z"
    now = created_timestamp({})
    assert len(now) == 20 and now.endswith("Z")
    with pytest.raises(CreatedError):
        created_timestamp({"SOURCE_DATE_EPOCH": "yesterday"})


def test_created_timestamp_bounds():
    assert created_timestamp({"SOURCE_DATE_EPOCH": "253402300799"}) == "9999-12-31T23:59:59Z"
    for bad in ("253402300800", "1" + "0" * 5000, "\u00b2", "\u0661\u0662", "-1", "1.5"):
        with pytest.raises(CreatedError, match="from 0 to 253402300799"):
            created_timestamp({"SOURCE_DATE_EPOCH": bad})
