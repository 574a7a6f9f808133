"""Each built-in behavior's simulation class on its own, and the scenario's ego state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aebcheck import physics
from aebcheck.behaviors import Behavior
from aebcheck.behaviors.assessment import CollisionAssessment, WarningAssessment
from aebcheck.behaviors.constant_speed_prediction import ConstantSpeedPrediction
from aebcheck.behaviors.forward_detection import ForwardDetection
from aebcheck.behaviors.truncated_exponential import TruncatedExponentialSensor
from aebcheck.behaviors.two_phase_brake import TwoPhaseBrake
from aebcheck.sim.draws import UniformBlock
from aebcheck.sim.world import World

MS = 1_000_000


class FakeEngine:
    """Records notes; output instant = activation + exec."""

    def __init__(self, exec_ns=0):
        self.notes, self.exec_ns, self.job_t = [], exec_ns, 0

    def output_time(self):
        return self.job_t + self.exec_ns

    def note(self, event, at_output=None):
        self.notes.append((event, self.job_t, self.output_time() if at_output is None else at_output))


def attach(behavior, exec_ns=0):
    behavior.engine = FakeEngine(exec_ns)
    return behavior


def job(b, t):
    b.engine.job_t = t
    return b.job(t)


@pytest.fixture
def world():
    return World(100 * MS, 160.44, 30.0, 4.0, 600 * MS)


class FakeStream:
    """A behavior stream whose bit generator yields the words of ``values`` (counts its creations)."""

    head = None

    def __init__(self, values):
        self.values, self.made = values, 0

    def bits(self, block=0):
        assert block == 0
        self.made += 1
        return Uniforms(self.values)

    def uniforms(self):
        return UniformBlock(self)


class Uniforms:
    def __init__(self, values):
        self.values = list(values)

    def random_raw(self, n):
        out = [int(u * 2**53) << 11 for u in self.values[:n]]
        self.values = self.values[n:]
        return np.array(out + [0] * (n - len(out)), dtype=np.uint64)


def test_world_before_and_after_brake_onset(world):
    assert world.gap(100 * MS) == 160.44 and world.gap(0) == pytest.approx(163.44)
    assert world.gap(1100 * MS) == pytest.approx(130.44)
    t3, t4 = world.brake(1100 * MS)
    assert (t3, t4) == (1700 * MS, 8900 * MS)
    assert world.state(t3) == (
        physics.remaining_speed(30, 4, 0.6),
        world.gap_onset - physics.response_distance(30, 4, 0.6),
    )
    assert world.state(t4) == (0.0, world.gap_onset - physics.stopping_distance(30, 4, 0.6))
    assert world.state(t4 + 10**9) == world.state(t4)
    s, v = physics.braking_state(0.3, 30, 4, 0.6)
    assert world.state(1400 * MS) == (v, world.gap_onset - s)
    assert world.brake(2000 * MS) == (t3, t4)  # braking starts once


def test_sensor_draws_only_in_range_and_detects_iff_u_below_p(world):
    rng = FakeStream([0.5, 0.2, 0.99, 0.0])
    params = {"r_g": 136.44, "r_max": 160.44, "p_at_max": math.exp(-1)}
    b = attach(TruncatedExponentialSensor(params, world, rng))
    assert b.wake(30 * MS) == 100 * MS and b.wake(150 * MS) == 150 * MS
    assert job(b, 99 * MS) is None and not rng.made  # beyond r_max: p = 0, no draw
    assert job(b, 100 * MS) is None  # p(r_max) = e^-1 = 0.37 < 0.5
    assert b.engine.notes == [("sample", 100 * MS, 100 * MS)]
    t = 200 * MS  # d = 157.44: p = exp(-(21/24)) = 0.417 > 0.2
    assert job(b, t) == (t, pytest.approx(157.44), 30.0)  # (t, d, closing speed)
    assert job(b, 300 * MS) is None  # 0.99 >= p
    assert job(b, 400 * MS) is not None
    assert [n[0] for n in b.engine.notes] == ["sample", "detection"] and b.engine.notes[1][1] == t
    assert rng.made == 1


def test_sensor_p_at_max_sets_lambda(world):
    b = TruncatedExponentialSensor({"r_g": 136.44, "r_max": 160.44, "p_at_max": 0.2}, world, FakeStream([]))
    assert b.lam == pytest.approx(-math.log(0.2))


def test_forward_detection_forwards_what_it_reads(world):
    b = attach(ForwardDetection({}, world, None), 10 * MS)
    assert job(b, 5) is None and b.engine.notes == []
    b.inputs[0] = (100 * MS, 160.44)
    assert job(b, 100 * MS) == (100 * MS, 160.44) and job(b, 200 * MS) == (100 * MS, 160.44)
    assert b.engine.notes == [("object", 100 * MS, 110 * MS)]


def test_prediction_ttr_with_horizon(world):
    b = attach(ConstantSpeedPrediction({"horizon": 90 * MS}, world, None), 30 * MS)
    assert b.wake(0) is None and job(b, 0) is None
    b.inputs[0] = (100 * MS, 160.44)
    assert b.wake(123) == 123
    tau, ttr = job(b, 150 * MS)
    # d_pred = 160.44 - 30 (0.15 + 0.09 - 0.1) = 156.24; TTR = (156.24 - 121.44) / 30 = 1.16
    assert tau == 150 * MS and ttr == pytest.approx(1.16, abs=1e-12)
    assert ttr == pytest.approx(physics.time_to_react(156.24, 30, 4, 0.6), abs=1e-12)
    assert b.engine.notes == [("track", 150 * MS, 180 * MS)]
    job(b, 190 * MS)
    assert len(b.engine.notes) == 1  # the track event is the first job's


def test_prediction_reads_each_detection_afresh_after_brake_onset(world):
    """The closing speed of a detection is kept from job to job only at constant ego
    speed: w = v(tau) - (v(t_m) - v_rel) at every job, whatever came before."""
    h = 90 * MS
    b = attach(ConstantSpeedPrediction({"horizon": h}, world, None))

    def expected(tau, det):
        t_m, d_m, w_m = det
        w = world.speed(tau) - (world.speed(t_m) - w_m)
        return (d_m - w * ((tau + h - t_m) / 1e9) - physics.matching_distance(w, 4.0, 0.6)) / w

    first, second = (100 * MS, 160.44, 30.0), (200 * MS, 157.44, 20.0)  # the second of a target at 10 m/s
    for det, taus in ((first, (150, 190)), (second, (230, 270, 310))):
        b.inputs[0] = det
        for tau in taus:
            assert job(b, tau * MS) == (tau * MS, expected(tau * MS, det))
    world.brake(1100 * MS)  # the same detection, now the ego brakes: v(tau) < v0
    for tau in (1200, 1500, 1700):
        assert job(b, tau * MS) == (tau * MS, expected(tau * MS, second))
    b.inputs[0] = (1600 * MS, 120.0, 25.0)  # measured while braking
    assert job(b, 1650 * MS) == (1650 * MS, expected(1650 * MS, b.inputs[0]))
    assert [n[0] for n in b.engine.notes] == ["track"]


@pytest.mark.parametrize(
    "cls, threshold, event", [(WarningAssessment, 800 * MS, "warning"), (CollisionAssessment, 0, "brake_request")]
)
def test_assessments_fire_once_below_threshold(world, cls, threshold, event):
    b = attach(cls({"threshold": threshold}, world, None), 10 * MS)
    limit = threshold / 1e9
    assert job(b, 1) is None
    b.inputs[0] = (0, limit)  # TTR == threshold: not below
    assert b.wake(5) is None and job(b, 5) is None
    b.inputs[0] = (0, limit - 1e-9)
    assert b.wake(7) == 7 and job(b, 7) is True and b.retired
    assert job(b, 9) is None and b.wake(9) is None
    assert b.engine.notes == [(event, 7, 7 + 10 * MS)]


def test_two_phase_brake(world):
    b = attach(TwoPhaseBrake({}, world, None))
    assert b.wake(3) is None and job(b, 3) is None
    b.inputs[0] = True
    assert job(b, 1000 * MS) is True and b.retired and job(b, 1010 * MS) is None
    assert b.engine.notes == [
        ("brake_onset", 1000 * MS, 1000 * MS),
        ("full_deceleration", 1000 * MS, 1600 * MS),
        ("standstill", 1000 * MS, 8800 * MS),
    ]
    assert world.onset == 1000 * MS


def test_behaviors_that_stay_awake_do(world):
    # the engine stops asking wake() once it has returned its argument: that must hold for all later t
    sensor = TruncatedExponentialSensor({"r_g": 136.44, "r_max": 160.44, "p_at_max": 0.2}, world, FakeStream([]))
    pred = ConstantSpeedPrediction({"horizon": 0}, world, None)
    pred.inputs[0] = (100 * MS, 160.44)
    for b, first in ((sensor, 100 * MS), (pred, 0)):
        assert type(b).stays_awake and b.wake(first) == first
        assert all(b.wake(x) == x and not b.retired for x in range(first, first + 10**10, 10**8 + 7))
    assert not TwoPhaseBrake.stays_awake and not Behavior.stays_awake  # it retires
