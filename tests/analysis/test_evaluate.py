"""Constraint values and violations on hand-made batches: limits, tolerances, missing steps."""

from __future__ import annotations

import numpy as np
import pytest

from aebcheck.analysis.evaluate import evaluate, evaluate_model, formal, tolerance_band
from aebcheck.model.types import (
    DecelerationConstraint,
    DetectionConstraint,
    LatencyConstraint,
    QuantityConstraint,
)
from aebcheck.physics import TOLERANCE
from aebcheck.sim.trace import NEVER

MS = 1_000_000


def test_latency_is_exact_on_integer_ns(batch_of):
    lead = [800 * MS, 800 * MS - 1, 800 * MS + 1, NEVER]
    b = batch_of({"t1": [0, 0, 0, 0], "t2": [*lead[:3], NEVER]})
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS), b)
    assert ev.violated.tolist() == [False, True, False, True]
    assert ev.missing.tolist() == [False, False, False, True]
    assert ev.values[:3].tolist() == [800.0, 800.0 - 1e-6, 800.0 + 1e-6]  # shown in ms
    assert np.isnan(ev.values[3])
    assert (ev.violations, ev.missing_count, ev.exact) == (2, 1, True)


def test_latency_upper_bound_and_missing_start(batch_of):
    b = batch_of({"a": [0, 0, NEVER], "b": [450 * MS, 450 * MS + 1, 5]})
    ev = evaluate(LatencyConstraint(from_step="a", to_step="b", max_ns=450 * MS), b)
    assert ev.violated.tolist() == [False, True, True]
    assert ev.missing.tolist() == [False, False, True]
    assert (ev.lower, ev.upper) == (None, 450.0)


def test_deceleration_tolerance_both_edges(batch_of):
    # v(t3) = 28.8, v(t4) = 0 over exactly 7.2 s: a mean of 4 m/s^2 exactly
    dt = 7_200_000_000
    inside = 28.8 * (1 - 0.5 * TOLERANCE)  # a hair under 4 m/s^2, within the tolerance
    outside = 28.8 * (1 - 2 * TOLERANCE)
    b = batch_of(
        {"t3": [0, 0, 0, 0, 0], "t4": [dt, dt, dt, NEVER, 0]},
        speed={"t3": [28.8, inside, outside, 28.8, 28.8], "t4": [0, 0, 0, 0, 0]},
    )
    ev = evaluate(DecelerationConstraint("t3", "t4", 4.0), b)
    assert ev.values[0] == pytest.approx(4.0, rel=1e-15)
    assert ev.violated.tolist() == [False, False, True, True, True]
    # the never-reached standstill and the zero-length interval are not measurable
    assert ev.missing.tolist() == [False, False, False, True, True]
    assert ev.quantity.unit == "m/s^2" and not ev.exact


def test_gap_tolerance_both_edges_at_zero(batch_of):
    b = batch_of({"t4": [1, 1, 1, 1, NEVER]}, gap={"t4": [0.0, -0.5e-9, -2e-9, 1.5, 0.0]})
    ev = evaluate(QuantityConstraint(step="t4", quantity="gap", min=0.0), b)
    assert ev.violated.tolist() == [False, False, True, False, True]
    assert ev.missing.tolist() == [False, False, False, False, True]
    assert tolerance_band(0.0) == TOLERANCE  # absolute 1e-9 m near 0


def test_speed_upper_bound_relative_tolerance(batch_of):
    b = batch_of({"s": [1, 1, 1]}, speed={"s": [30.0 * (1 + 0.5e-9), 30.0 * (1 + 2e-9), 10.0]})
    ev = evaluate(QuantityConstraint(step="s", quantity="speed", max=30.0), b)
    assert ev.violated.tolist() == [False, True, False]
    assert ev.quantity.unit == "m/s"


def test_detection_never_is_infinite_and_violated(batch_of):
    b = batch_of({"in_range": [0, 0, 0, NEVER], "acquired": [450 * MS, 450 * MS + 1, NEVER, 3]})
    ev = evaluate(DetectionConstraint("in_range", "acquired", 450 * MS), b)
    assert ev.violated.tolist() == [False, True, True, True]
    assert ev.values[2] == np.inf and np.isnan(ev.values[3])
    assert ev.missing.tolist() == [False, False, True, True]


def test_black_box_steps_resolve_to_their_realization(batch_of):
    b = batch_of({"warned": [0], "brake_onset": [900 * MS]})
    realize = {"t1": "warned", "t2": "brake_onset"}.get
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS), b, realize)
    assert ev.values.tolist() == [900.0] and not ev.violated[0]
    with pytest.raises(ValueError, match="not recorded"):
        evaluate(LatencyConstraint(from_step="t1", to_step="nowhere", min_ns=1), b, realize)


def test_formal_notation():
    assert formal(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS)) == "t2 - t1 >= 800 ms"
    assert formal(LatencyConstraint(from_step="a", to_step="b", max_ns=10 * MS)) == "b - a <= 10 ms"
    both = LatencyConstraint(from_step="a", to_step="b", min_ns=5 * MS, max_ns=10 * MS)
    assert formal(both) == "5 ms <= b - a <= 10 ms"
    assert formal(DecelerationConstraint("t3", "t4", 4.0)) == "(v(t3) - v(t4)) / (t4 - t3) >= 4 m/s^2"
    assert formal(QuantityConstraint(step="t4", quantity="gap", min=0.0)) == "gap(t4) >= 0 m"
    assert formal(QuantityConstraint(step="t4", quantity="speed", min=1.0, max=2.5)) == "1 m/s <= speed(t4) <= 2.5 m/s"
    assert formal(DetectionConstraint("in_range", "acquired", 450 * MS)) == "P(acquired - in_range > 450 ms)"


def test_evaluate_model_covers_every_constrained_requirement(baseline, baseline_runs):
    evs = evaluate_model(baseline, baseline_runs)
    assert list(evs) == [r.id for r in baseline.constrained]
    # by construction of the batch: lead < 800 ms iff acquired later than 430 ms
    acq = baseline_runs.time("acquired")
    assert np.array_equal(evs["ECREQ-2"].violated, acq > 430 * MS)
    assert np.array_equal(evs["ACQ-BUDGET"].violated, acq > 450 * MS)
    assert np.array_equal(evs["DET-ERROR-RATE"].violated, evs["ACQ-BUDGET"].violated)
    assert not evs["ECREQ-1.1"].violated.any() and not evs["ECREQ-1.2"].violated.any()
