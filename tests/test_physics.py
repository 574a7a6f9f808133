"""The physics formulas against values computed by hand (docs/physics.md shows the arithmetic).

Case study: v = 30 m/s, a_const = 4 m/s^2, t_response = 0.6 s,
r_g = 136.44 m, r_max = 160.44 m.
"""

from __future__ import annotations

import math

import pytest

from aebcheck import physics as ph

V, A, TR = 30.0, 4.0, 0.6
RG, RMAX = 136.44, 160.44


def test_response_phase():
    # s_r = 30 * 0.6 - 4 * 0.6^2 / 6 = 18 - 0.24 = 17.76 m
    assert ph.response_distance(V, A, TR) == pytest.approx(17.76, abs=1e-12)
    # v_rem = 30 - 0.5 * 4 * 0.6 = 28.8 m/s
    assert ph.remaining_speed(V, A, TR) == pytest.approx(28.8, abs=1e-12)


def test_constant_phase():
    # t_c = 28.8 / 4 = 7.2 s; s_c = 28.8 * 7.2 - 4 * 7.2^2 / 2 = 207.36 - 103.68 = 103.68 m
    assert ph.constant_time(V, A, TR) == pytest.approx(7.2, abs=1e-12)
    assert ph.constant_distance(V, A, TR) == pytest.approx(103.68, abs=1e-12)


def test_stopping_distance_and_time():
    # s_stop = 17.76 + 103.68 = 121.44 m; t_stop = 0.6 + 7.2 = 7.8 s
    assert ph.stopping_distance(V, A, TR) == pytest.approx(121.44, abs=1e-12)
    assert ph.stopping_time(V, A, TR) == pytest.approx(7.8, abs=1e-12)
    # at 20 m/s: s_r = 12 - 0.24 = 11.76, v_rem = 18.8, s_c = 18.8^2 / 8 = 44.18 -> 55.94 m
    assert ph.stopping_distance(20.0, A, TR) == pytest.approx(55.94, abs=1e-12)


def test_time_to_react():
    # TTR = (d - 121.44) / 30: 0.8 s at d = 145.44 m (warning), 0 at d = 121.44 m (brake)
    assert ph.time_to_react(145.44, V, A, TR) == pytest.approx(0.8, abs=1e-12)
    assert ph.time_to_react(121.44, V, A, TR) == pytest.approx(0.0, abs=1e-12)
    # at r_max: (160.44 - 121.44) / 30 = 1.3 s; negative when already too close
    assert ph.time_to_react(RMAX, V, A, TR) == pytest.approx(1.3, abs=1e-12)
    assert ph.time_to_react(91.44, V, A, TR) == pytest.approx(-1.0, abs=1e-12)


def test_braking_state_over_the_profile():
    assert ph.braking_state(-1.0, V, A, TR) == (0.0, V)
    # mid-ramp, jerk j = 4 / 0.6: s = 30 * 0.3 - j 0.3^3 / 6 = 9 - 0.03; v = 30 - j 0.3^2 / 2 = 29.7
    s, v = ph.braking_state(0.3, V, A, TR)
    assert (s, v) == (pytest.approx(8.97, abs=1e-12), pytest.approx(29.7, abs=1e-12))
    s, v = ph.braking_state(TR, V, A, TR)  # end of the ramp: the response phase's values
    assert (s, v) == (pytest.approx(17.76, abs=1e-12), pytest.approx(28.8, abs=1e-12))
    # 1 s into the constant phase: 17.76 + 28.8 - 2 = 44.56 m, 24.8 m/s
    s, v = ph.braking_state(TR + 1.0, V, A, TR)
    assert (s, v) == (pytest.approx(44.56, abs=1e-12), pytest.approx(24.8, abs=1e-12))
    for tau in (7.8, 100.0):  # at and after standstill
        s, v = ph.braking_state(tau, V, A, TR)
        assert (s, v) == (pytest.approx(121.44, abs=1e-9), 0.0)
    # the mean deceleration of the constant phase is a_const exactly: 28.8 m/s over 7.2 s
    assert (ph.remaining_speed(V, A, TR) - 0.0) / ph.constant_time(V, A, TR) == pytest.approx(4.0, rel=1e-15)


def test_detection_probability():
    assert ph.detection_probability(100.0, RG, RMAX) == 1.0
    assert ph.detection_probability(RG, RG, RMAX) == 1.0  # guaranteed up to and at r_g
    assert ph.detection_probability(RG + 12.0, RG, RMAX) == pytest.approx(math.exp(-0.5), rel=1e-15)
    assert ph.detection_probability(RMAX, RG, RMAX) == pytest.approx(math.exp(-1.0), rel=1e-15)  # paper: e^-1
    assert ph.detection_probability(RMAX + 1e-9, RG, RMAX) == 0.0  # nothing beyond r_max
    lam = ph.detection_lambda(0.2)  # the figure caption's 0.2 at r_max
    assert lam == pytest.approx(1.6094379124341003, rel=1e-15)
    assert ph.detection_probability(RMAX, RG, RMAX, lam) == pytest.approx(0.2, rel=1e-14)


def test_tolerance_is_one_part_per_billion():
    assert ph.TOLERANCE == 1e-9


def test_min_braking_speed_is_half_the_ramp_speed_loss():
    # a t_r / 2 = 4 m/s^2 x 0.6 s / 2 = 1.2 m/s: the speed lost during the response phase
    assert ph.min_braking_speed(A, TR) == pytest.approx(1.2)
    assert ph.remaining_speed(ph.min_braking_speed(A, TR), A, TR) == pytest.approx(0.0)


def test_the_vectorised_sensor_model_far_inside_r_g_is_1_without_an_overflow_warning():
    import warnings

    import numpy as np

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # exp(+large) overflows there; the value is dropped by np.where
        p = ph.detection_probability_array(np.array([-1e6, 100.0, 150.0, 200.0]), 136.44, 160.44)
    assert p.tolist()[:2] == [1.0, 1.0] and 0 < p[2] < 1 and p[3] == 0.0
