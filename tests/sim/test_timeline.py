"""Replaying one run job by job (aebcheck.sim.timeline): the same steps as the batch."""

from __future__ import annotations

import itertools

import pytest

from aebcheck.sim import simulate
from aebcheck.sim.timeline import replay
from aebcheck.sim.trace import NEVER


@pytest.mark.parametrize("variant", ["baseline", "baseline_20hz", "baseline_literal"])
def test_replayed_steps_are_the_batch_steps(variant, request):
    model = request.getfixturevalue(variant)
    batch = simulate(model, 40, 5, jobs=1)
    for row in range(batch.runs):
        timeline = replay(model, int(batch.run_index[row]), 5)
        assert [timeline.steps[s] for s in batch.step_ids] == batch.times[row].tolist()


def test_jobs_follow_the_activation_grid_and_explain_the_steps(baseline):
    timeline = replay(baseline, 3, 11)
    assert list(timeline.jobs) == [f.id for f in baseline.functions]
    for f in baseline.functions:
        jobs = timeline.jobs[f.id]
        acts = [j.activation_ns for j in jobs]
        assert acts == sorted(acts)
        period = getattr(f.activation, "period_ns", None)
        if period:  # periodic: one job per period, none skipped on the plain path
            assert {b - a for a, b in itertools.pairwise(acts)} == {period}
        for j in jobs:
            assert j.output_ns is None or j.output_ns >= j.activation_ns
            assert not j.published or j.output_ns is not None
    # the acquisition step is the sample instant of the first sample that detected
    hits = [j for j in timeline.jobs["data_acquisition"] if j.published]
    assert hits and hits[0].activation_ns == timeline.steps["acquired"]
    # before t0 the object is beyond r_max: no sample can detect it
    assert not any(
        j.published for j in timeline.jobs["data_acquisition"] if j.activation_ns < timeline.steps["in_range"]
    )
    # the warning is the output of the one warning job that published
    (warning,) = [j for j in timeline.jobs["warning_assessment"] if j.published]
    assert warning.output_ns == timeline.steps["warned"] == timeline.steps["t1"]
    onset = [j for j in timeline.jobs["brake_control"] if j.activation_ns == timeline.steps["brake_onset"]]
    assert len(onset) == 1


def test_window_keeps_the_steps_and_the_jobs_inside():
    from aebcheck.sim.timeline import Job, Timeline

    tl = Timeline(0, 1, 30.0, {"a": 5, "b": NEVER}, {"f": (Job(1, None, False), Job(5, 6, True), Job(9, None, False))})
    shown = tl.window(2, 9)
    assert shown.steps == tl.steps and [j.activation_ns for j in shown.jobs["f"]] == [5, 9]
