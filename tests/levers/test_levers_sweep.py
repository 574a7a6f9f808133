"""Sweeps on the case study: grid order, common random numbers, run accounting,
sweep.json determinism and schema."""

import json
from pathlib import Path

import jsonschema
import numpy as np
import pytest

import aebcheck.levers.sweep as sweep_mod
from aebcheck.levers.document import dumps, sweep_document
from aebcheck.levers.grid import LeverError, parse_lever
from aebcheck.levers.sweep import RunAccountingError, check_runs, overall, prepare_sweep, run_sweep
from aebcheck.model import ModelError
from aebcheck.sim.trace import Batch

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
FREQ = "functions.data_acquisition.activation.periodic.frequency"
SCHEMA = json.loads((ROOT / "schemas" / "sweep.schema.json").read_text())


@pytest.fixture(scope="module")
def small_sweep():
    return run_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,20Hz")], runs=600, seed=7, jobs=1)


def test_sweep_judges_every_requirement_per_configuration(small_sweep):
    assert [r.configuration.overrides[FREQ] for r in small_sweep.results] == ["10Hz", "20Hz"]
    ids = [r.id for r in small_sweep.requirements]
    assert "ECREQ-2" in ids and "ACQ-BUDGET" in ids
    for r in small_sweep.results:
        assert r.runs == 600 and [o.id for o in r.outcomes] == ids
    at10, at20 = small_sweep.results
    # the paper: the warning lead time fails at 10 Hz; at 20 Hz its violations are far fewer
    assert at10.outcome("ECREQ-2").decision.verdict == "fail" and at10.verdict == "fail"
    assert at20.outcome("ECREQ-2").decision.violations < at10.outcome("ECREQ-2").decision.violations
    assert at10.model_sha256 != at20.model_sha256


def test_sweep_json_is_deterministic_and_valid(small_sweep, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    text = dumps(sweep_document(small_sweep))
    again = run_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,20Hz")], runs=600, seed=7, jobs=2, chunk_size=150)
    assert dumps(sweep_document(again)) == text  # same bytes with 2 workers and other chunks
    doc = json.loads(text)
    jsonschema.validate(doc, SCHEMA)
    assert doc["created"] == "2023-11-14T22:13:20Z"
    assert doc["levers"][0]["values"][1] == {"text": "20Hz", "si": 20.0, "dimension": "frequency"}
    ecreq2 = next(r for r in doc["configurations"][0]["requirements"] if r["id"] == "ECREQ-2")
    assert ecreq2["violations"] / ecreq2["runs"] == ecreq2["violation_rate"]
    assert ecreq2["interval"][0] <= ecreq2["violation_rate"] <= ecreq2["interval"][1]


def test_every_configuration_gets_the_same_seed_and_runs(monkeypatch):
    calls = []
    real = sweep_mod.simulate

    def spy(model, runs, seed, **kw):
        calls.append((runs, seed))
        return real(model, runs, seed, **kw)

    monkeypatch.setattr(sweep_mod, "simulate", spy)
    run_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,15Hz,20Hz")], runs=50, seed=11, jobs=1)
    assert calls == [(50, 11)] * 3


def test_common_random_numbers_same_draws_where_the_lever_does_not_reach():
    # the prediction horizon acts after acquisition: with common random numbers every
    # run samples the object exactly as before, so the acquisition evidence is identical
    # (a difference of exactly zero), while the braking side changes (h = 0 is the
    # paper's literal rule: the vehicle no longer stops in front of the object)
    lever = parse_lever("functions.trajectory_prediction.params.horizon=90 ms,0 ms")
    a, b = run_sweep(BASELINE, [lever], runs=300, seed=3, jobs=1).results
    for rid in ("ACQ-BUDGET", "DET-ERROR-RATE", "DET-BUDGET"):
        assert a.outcome(rid).decision == b.outcome(rid).decision
    assert a.outcome("ACQ-BUDGET").decision.violations > 0
    assert a.outcome("ECREQ-1.2").decision.violations == 0 < b.outcome("ECREQ-1.2").decision.violations
    # without common random numbers (another seed) the acquisition evidence is noise:
    # the same runs acquire the object at other instants (equal violation counts can
    # still happen by chance, so compare the runs themselves)
    from aebcheck.model import load_model
    from aebcheck.sim import simulate

    h0 = load_model(BASELINE, overrides={"functions.trajectory_prediction.params.horizon": "0 ms"})
    acquired = simulate(load_model(BASELINE), 300, 3, jobs=1).time("acquired")
    same = acquired == simulate(h0, 300, 3, jobs=1).time("acquired")
    other = acquired == simulate(h0, 300, 4, jobs=1).time("acquired")
    assert same.all() and not other.any()


def test_bad_values_fail_before_any_simulation(monkeypatch):
    monkeypatch.setattr(sweep_mod, "simulate", lambda *a, **k: pytest.fail("simulated"))
    with pytest.raises(ModelError):
        prepare_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,fast")])
    with pytest.raises(LeverError):
        prepare_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz"), parse_lever(f"{FREQ}=20Hz")])


def _batch(index):
    n = len(index)
    return Batch(
        ("a",),
        np.array(index, dtype=np.int64),
        np.zeros(n),
        np.zeros((n, 1), dtype=np.int64),
        np.zeros((n, 1)),
        np.zeros((n, 1)),
        np.zeros(n, dtype=np.int64),
    )


def test_check_runs_refuses_lost_or_double_counted_runs():
    check_runs(_batch([0, 1, 2]), 3)
    with pytest.raises(RunAccountingError, match="3 distinct"):
        check_runs(_batch([0, 1, 1, 2]), 3)  # a chunk counted twice
    with pytest.raises(RunAccountingError):
        check_runs(_batch([0, 2]), 3)  # a chunk lost


def test_overall_verdict():
    assert overall(["pass", "pass"]) == "pass"
    assert overall(["pass", "inconclusive"]) == "inconclusive"
    assert overall(["inconclusive", "fail"]) == "fail"
    assert overall([]) == "inconclusive"


def test_with_an_executor_the_next_configuration_is_queued_before_this_one_is_judged(monkeypatch):
    import concurrent.futures as cf

    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")  # the two documents compared share their date
    from aebcheck.levers.sweep import execute_sweep

    class Counting(cf.ThreadPoolExecutor):
        """Counts the chunks it was handed; each chunk names its model by sha256."""

        def __init__(self):
            super().__init__(2)
            self.models: list[str] = []

        def submit(self, fn, model, *args):
            self.models.append(model.sha256)
            return super().submit(fn, model, *args)

    plan = prepare_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,15Hz,20Hz")])
    seen_when_judged = []
    with Counting() as pool:
        done = execute_sweep(
            plan,
            runs=120,
            seed=3,
            executor=pool,
            chunk_size=40,
            on_result=lambda r, total: seen_when_judged.append(list(dict.fromkeys(pool.models))),
        )
    shas = [m.sha256 for m in plan.models]
    # when configuration k is reported, configuration k + 1 has been handed out already
    assert seen_when_judged == [shas[:2], shas[:3], shas[:3]]
    assert pool.models == [s for s in shas for _ in range(3)]  # 3 chunks each, in grid order
    alone = run_sweep(BASELINE, [parse_lever(f"{FREQ}=10Hz,15Hz,20Hz")], runs=120, seed=3, jobs=1)
    assert dumps(sweep_document(done)) == dumps(sweep_document(alone))
