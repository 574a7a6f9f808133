"""The reference case study: an independent closed-form oracle per run, and the
numbers the paper's case study must show (its violation probabilities: against the
exact ones in tests/analysis/analytic/test_sim_consistency.py)."""

from __future__ import annotations

import numpy as np
import pytest

from aebcheck import physics
from aebcheck.sim import draws, simulate, simulate_run
from aebcheck.sim.trace import NEVER

MS = 1_000_000


def grid(phase: int, period: int, t: int) -> int:
    """First instant phase + k period >= t."""
    return phase + max(0, -(-(t - phase) // period)) * period


def oracle(seed: int, i: int, sensor_period: int, h_ns: int) -> dict[str, int]:
    """The baseline's steps computed directly from run i's random streams."""
    T0 = max(sensor_period, 40 * MS)  # t0 = T_pre = the largest period
    words = draws.bits(seed, i, draws.PHASES).random_raw(3).tolist()
    ph_da, ph_tp, ph_bc = (
        draws.phase_from_word(w, 0, p - 1) for w, p in zip(words, (sensor_period, 40 * MS, 10 * MS), strict=True)
    )
    us = iter(draws.stream(seed, i, draws.BEHAVIOR, 0).random(400).tolist())
    v, a, t_r = 30.0, 4.0, 0.6
    t = grid(ph_da, sensor_period, T0)
    while True:  # the first successful sample
        d = 160.44 - v * (t - T0) / 1e9
        if next(us) < physics.detection_probability(d, 136.44, 160.44, 1.0):
            break
        t += sensor_period
    acquired, detected = t, t + 10 * MS
    tracking = grid(ph_tp, 40 * MS, detected)

    def first_tau(threshold: float) -> int:
        tau = tracking
        while True:
            d_pred = (160.44 - v * (acquired - T0) / 1e9) - v * (tau + h_ns - acquired) / 1e9
            if physics.time_to_react(d_pred, v, a, t_r) < threshold:
                return tau
            tau += 40 * MS

    tau_w, tau_b = first_tau(0.8), first_tau(0.0)
    onset = grid(ph_bc, 10 * MS, tau_b + 40 * MS)
    return {
        "acquired": acquired,
        "detected": detected,
        "tracking": tracking,
        "predicted": tracking + 30 * MS,
        "warned": tau_w + 40 * MS,
        "assessing": tau_b + 30 * MS,
        "brake_requested": tau_b + 40 * MS,
        "brake_onset": onset,
        "full_deceleration": onset + 600 * MS,
        "standstill": onset + 7800 * MS,
    }


@pytest.mark.parametrize("variant", ["baseline", "baseline_20hz", "baseline_literal"])
def test_every_step_matches_the_closed_form_oracle(variant, request):
    model = request.getfixturevalue(variant)
    period = model.function("data_acquisition").activation.period_ns
    h = model.function("trajectory_prediction").params["horizon"]
    for i in range(150):
        tr = simulate_run(model, i, 7)
        expected = oracle(7, i, period, h)
        got = {k: tr.steps[k].time_ns for k in expected}
        assert got == expected, i
        assert tr.steps["in_range"].time_ns == max(period, 40 * MS) and tr.steps["t0"] == tr.steps["in_range"]
        assert tr.steps["t1"] == tr.steps["warned"] and tr.steps["t4"] == tr.steps["standstill"]


def test_braking_profile_numbers(baseline):
    tr = simulate_run(baseline, 3, 11)
    t2, t3, t4 = (tr.steps[k] for k in ("t2", "t3", "t4"))
    assert t4.time_ns - t2.time_ns == 7_800_000_000  # t_stop(30 m/s)
    assert t3.time_ns - t2.time_ns == 600_000_000  # t_response
    assert (t2.speed, t3.speed, t4.speed) == (30.0, physics.remaining_speed(30, 4, 0.6), 0.0)
    assert t3.speed == pytest.approx(28.8, abs=1e-12)
    # gap bookkeeping: the object distance shrinks by s_response, then by s_const
    assert t2.gap - t3.gap == pytest.approx(17.76, abs=1e-9)
    assert t2.gap - t4.gap == pytest.approx(121.44, abs=1e-9)
    # ECREQ-1.1 sits exactly on its limit: mean deceleration t3 -> t4 is a_const
    decel = (t3.speed - t4.speed) / ((t4.time_ns - t3.time_ns) / 1e9)
    assert abs(decel - 4.0) <= physics.TOLERANCE * 4.0


def test_mean_deceleration_is_a_const_for_other_speeds(baseline):
    import dataclasses

    from aebcheck.model import types as t

    model = dataclasses.replace(baseline, scenario=t.Scenario(t.Uniform(20.0, 30.0)))
    batch = simulate(model, 200, 5, jobs=1)
    t3, t4 = batch.col("t3"), batch.col("t4")
    decel = (batch.speed[:, t3] - batch.speed[:, t4]) / ((batch.times[:, t4] - batch.times[:, t3]) / 1e9)
    assert np.all(np.abs(decel - 4.0) <= physics.TOLERANCE * 4.0)
    assert len(set(batch.v0.tolist())) == 200 and batch.v0.min() >= 20.0 and batch.v0.max() <= 30.0
    assert np.all(batch.gap[:, batch.col("t4")] > 0.0)


def test_stopping_gap_with_and_without_prediction_horizon(baseline, baseline_literal):
    b, lit = simulate(baseline, 2000, 3, jobs=1), simulate(baseline_literal, 2000, 3, jobs=1)
    with_h, literal = b.gap[:, b.col("t4")], lit.gap[:, lit.col("t4")]
    assert np.array_equal(b.gap[:, b.col("t4")], b.gap[:, b.col("standstill")])
    # h = 90 ms covers the worst-case delay (40 + 30 + 10 + 10 ms): onset within
    # (40, 90) ms after the TTR crossing at tau + h, so gap = v (h - delay) in (0, 1.5) m
    assert with_h.min() > 0.0 and with_h.max() < 1.5
    assert with_h.min() < 0.1 and with_h.max() > 1.4  # both ends are reached
    # h = 0: the same delay is unaccounted for: gap in (-2.7, -1.2) m, a collision every run
    assert literal.max() < -1.2 + 1e-9 and literal.min() > -2.7


def test_a_short_warning_lead_means_a_late_detection(baseline):
    # P(t2 - t1 < 800 ms) and P(acquired - t0 > 450 ms) against the exact probabilities
    # of aebcheck.analysis.analytic: tests/analysis/analytic/test_sim_consistency.py
    n = 4000
    # the warning lead is at least 800 ms whenever the track existed before the
    # warning job (warned = tau_w + 30 + 10 ms); a short lead means the warning
    # came from the first track job, i.e. the detection was late
    b = simulate(baseline, n, 2025, jobs=1)
    early = b.time("tracking") < b.time("warned") - 40 * MS
    lead = b.time("t2") - b.time("t1")
    assert early.sum() > 0.8 * n and np.all(lead[early] >= 800 * MS)
    assert np.all(~early[lead < 800 * MS])
    assert NEVER not in b.time("acquired")
