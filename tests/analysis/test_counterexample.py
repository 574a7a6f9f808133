"""Counterexamples: the worst violating run is chosen by hand-checkable rules and replayed."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aebcheck.analysis import judge
from aebcheck.analysis.counterexample import MARGIN_NS, MAX_SPAN_NS, counterexample, worst_row
from aebcheck.analysis.evaluate import Evaluation, MeasuredQuantity, evaluate_model
from aebcheck.analysis.results import Results
from aebcheck.model import load_model
from aebcheck.sim import simulate

LATENCY = MeasuredQuantity("latency", "ms")


def ev(values, violated, missing=None, lower=None, upper=None) -> Evaluation:
    values = np.array(values, dtype=float)
    return Evaluation(
        LATENCY, values, np.array(violated), np.array(missing or [False] * len(values)), lower, upper, True
    )


def test_worst_row_is_the_widest_margin_missing_first_lowest_index_on_ties():
    # t2 - t1 >= 800: 700 is 100 short, 650 is 150 short
    assert worst_row(ev([900, 700, 650, 850], [False, True, True, False], lower=800)) == 2
    # an upper limit: the largest excess
    assert worst_row(ev([460, 500, 440], [True, True, False], upper=450)) == 1
    # a run where a needed step never occurred is the worst of all
    assert worst_row(ev([100, np.nan, 50], [True, True, True], [False, True, False], lower=800)) == 1
    # equal margins: the lowest run index
    assert worst_row(ev([700, 700], [True, True], lower=800)) == 0
    # a detection that never came (+inf) beats any late one
    assert worst_row(ev([500, np.inf], [True, True], upper=450)) == 1
    assert worst_row(ev([900, 950], [False, False], lower=800)) is None


@pytest.fixture(scope="module")
def baseline_analysed():
    model = load_model("models/aeb_highway_baseline.yaml")
    batch = simulate(model, 1500, 20251001, jobs=1)
    return model, batch, judge(model, batch, seed=20251001)


def test_the_failing_warning_requirement_gets_its_shortest_lead_time(baseline_analysed):
    model, batch, results = baseline_analysed
    (cx,) = [c for c in results.counterexamples if c.requirement == "ECREQ-2"]
    lead = (batch.times[:, batch.col("t2")] - batch.times[:, batch.col("t1")]) / 1e6
    row = int(np.argmin(lead))
    assert cx.run == int(batch.run_index[row]) and cx.value == pytest.approx(lead[row]) and cx.unit == "ms"
    assert [cx.steps[s] for s in batch.step_ids] == batch.times[row].tolist()  # the replay is that run
    # the window: 100 ms before t0 up to 100 ms after t2, the latest step ECREQ-2 names
    assert cx.window == (max(0, cx.steps["t0"] - MARGIN_NS), cx.steps["t2"] + MARGIN_NS)
    assert [lane.function for lane in cx.lanes] == [f.id for f in model.functions]
    for lane in cx.lanes:
        assert all(cx.window[0] <= a <= cx.window[1] for a, _, _ in lane.jobs)
    # requirements that pass get none
    passing = {r.id for r in results.requirements if r.verdict == "pass"}
    assert passing and not passing & {c.requirement for c in results.counterexamples}


def test_counterexamples_survive_results_json(baseline_analysed):
    _, _, results = baseline_analysed
    text = results.to_json()
    again = Results.from_json(text)
    assert again == results and again.to_json() == text
    cx = json.loads(text)["counterexamples"][0]
    assert set(cx) == {"requirement", "run", "value", "unit", "steps", "window", "lanes"}
    assert all(len(job) == 3 for lane in cx["lanes"] for job in lane["jobs"])


def test_a_long_constraint_is_cut_to_the_span_and_to_the_last_job():
    # ECREQ-1.2 (the gap at standstill, t4 ~ 9 s after t0) fails in the literal model (h = 0)
    model = load_model("models/aeb_highway_literal.yaml")
    batch = simulate(model, 400, 20251001, jobs=1)
    evaluation = evaluate_model(model, batch)["ECREQ-1.2"]
    cx = counterexample(model, batch, "ECREQ-1.2", evaluation, 20251001)
    assert cx is not None and cx.value is not None and cx.value < 0  # a collision
    start, stop = cx.window
    assert stop - start <= MAX_SPAN_NS + 2 * MARGIN_NS and cx.steps["t4"] > stop
    last_job = max(a for lane in cx.lanes for a, _, _ in lane.jobs)
    assert stop == last_job + MARGIN_NS  # the run ends once every step is known
