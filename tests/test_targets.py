"""Moving and braking targets: hand-computed values of docs/physics.md ("Targets")."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from aebcheck import physics
from aebcheck.physics import Target, encounter, matching_distance, target_state, time_to_collision
from aebcheck.sim.world import MovingWorld, World

MS = 1_000_000
U50 = 50 / 3.6  # 13.889 m/s


def test_target_state_moving_and_braking() -> None:
    assert target_state(2.0, Target(10.0)) == (20.0, 10.0)
    assert target_state(-1.0, Target(10.0)) == (-10.0, 10.0)  # before t0: constant speed
    x, u = target_state(1.0, Target(U50, 6.0))
    assert x == pytest.approx(U50 - 3.0) and u == pytest.approx(U50 - 6.0)
    # at rest after u / a = 2.3148 s, having travelled u^2 / (2 a) = 16.075 m
    assert target_state(5.0, Target(U50, 6.0)) == (pytest.approx(U50**2 / 12), 0.0)
    assert Target(U50, 6.0).stop_s == pytest.approx(2.3148148)
    assert Target().stop_s == 0.0 and Target(10.0).stop_s == math.inf


def test_matching_distance_is_the_stopping_distance_of_the_closing_speed() -> None:
    # 10 m/s closing, 4 m/s^2, 0.6 s: 6 - 0.24 + 8.8^2 / 8 = 15.44 m
    assert matching_distance(10.0, 4.0, 0.6) == pytest.approx(15.44)
    assert matching_distance(30.0, 4.0, 0.6) == physics.stopping_distance(30.0, 4.0, 0.6)
    # below a t_r / 2 = 1.2 m/s the speeds match in the ramp: 2/3 w sqrt(2 w t_r / a)
    assert matching_distance(1.0, 4.0, 0.6) == pytest.approx(2 / 3 * math.sqrt(0.3))
    assert matching_distance(0.0, 4.0, 0.6) == 0.0 and matching_distance(-1.0, 4.0, 0.6) == 0.0


def test_time_to_collision() -> None:
    assert time_to_collision(20.0, 10.0) == 2.0
    assert time_to_collision(20.0, 0.0) == math.inf and time_to_collision(20.0, -1.0) == math.inf


def test_moving_target_braking_from_20_m_leaves_4_56_m() -> None:
    # ego 20 m/s, target 10 m/s, braking at the gap 20 m: 20 - 15.44 = 4.56 m left when
    # the speeds match, 0.6 + 8.8 / 4 = 2.8 s after onset; speed reduction 10 m/s
    e = encounter(20.0, 20.0, 0.0, 4.0, 0.6, Target(10.0))
    assert e.contact_s is None and e.impact_speed == 0.0
    assert e.min_gap == pytest.approx(4.56) and e.ego_speed == pytest.approx(10.0)


def test_moving_target_contact_and_impact_speed() -> None:
    # braking at 10 m: 5.76 m in the ramp, then 8.8 s - 2 s^2 = 4.24 m:
    # s = (8.8 - sqrt(43.52)) / 4 = 0.5508 s; impact sqrt(8.8^2 - 8 x 4.24) = 6.597 m/s
    e = encounter(10.0, 20.0, 0.0, 4.0, 0.6, Target(10.0))
    assert e.contact_s == pytest.approx(0.6 + (8.8 - math.sqrt(43.52)) / 4)
    assert e.impact_speed == pytest.approx(math.sqrt(43.52)) and e.min_gap == 0.0
    assert e.ego_speed == pytest.approx(10.0 + math.sqrt(43.52))


def test_no_braking_hits_at_constant_closing_speed() -> None:
    e = encounter(20.0, 20.0, None, 4.0, 0.6, Target(10.0))
    assert e.contact_s == pytest.approx(2.0) and (e.impact_speed, e.ego_speed) == (10.0, 20.0)


def test_ccrb_lead_braking_hits_an_unbraked_ego() -> None:
    # both at 50 km/h, 12 m apart, the lead brakes at 6 m/s^2: gap 12 - 3 t^2, contact at
    # 2 s (the lead still moves: it stops at 2.31 s), impact 6 x 2 = 12 m/s
    e = encounter(12.0, U50, None, 4.0, 0.6, Target(U50, 6.0))
    assert e.contact_s == pytest.approx(2.0) and e.impact_speed == pytest.approx(12.0)
    # 40 m, 2 m/s^2: gap 40 - t^2, contact at sqrt(40) = 6.32 s < 6.94 s, impact 12.65 m/s
    e = encounter(40.0, U50, None, 4.0, 0.6, Target(U50, 2.0))
    assert e.contact_s == pytest.approx(math.sqrt(40)) and e.impact_speed == pytest.approx(2 * math.sqrt(40))


def test_stationary_object_matches_the_stopping_rule() -> None:
    # the reference case: onset at gap 160.44 - 30 x 1.3 = 121.44 m = s_stop: a touch, no contact
    e = encounter(160.44, 30.0, 1.3, 4.0, 0.6, Target())
    assert e.contact_s is None and e.impact_speed == 0.0 and e.min_gap == pytest.approx(0.0, abs=1e-9)
    # 0.1 s later: 3 m short; the last 3 m at 4 m/s^2 from rest backwards: impact sqrt(2 x 4 x 3)
    e = encounter(160.44, 30.0, 1.4, 4.0, 0.6, Target())
    assert e.impact_speed == pytest.approx(math.sqrt(24.0)) and e.ego_speed == pytest.approx(math.sqrt(24.0))


def test_an_ego_at_rest_short_of_the_object_never_reaches_it() -> None:
    # braking at 100 m, 40 km/h, 6 m/s^2, 0.3 s: at rest 11.93 m in, 88 m short; the rounding of
    # the closed form (1e-15 m/s at standstill) must not creep into a contact after ages
    for v0 in (40 / 3.6, 11.111111111111112, 30.0):
        e = encounter(120.0, v0, 1.0, 6.0, 0.3, Target())
        assert e.contact_s is None and e.impact_speed == 0.0 and e.ego_speed == 0.0
        assert e.min_gap == pytest.approx(120.0 - v0 - physics.stopping_distance(v0, 6.0, 0.3))


def test_world_with_a_moving_target() -> None:
    w = MovingWorld(Target(10.0), 100 * MS, 50.0, 20.0, 4.0, 600 * MS)
    assert w.gap(1100 * MS) == pytest.approx(40.0)  # closing at 10 m/s
    assert w.closing_speed(1100 * MS) == 10.0 and w.target_speed(1100 * MS) == 10.0
    w.brake(3100 * MS)  # at the gap 20 m
    t_match = 3100 * MS + 2800 * MS
    assert w.gap(t_match) == pytest.approx(4.56) and w.speed(t_match) == pytest.approx(10.0)


def test_the_world_of_a_run_is_chosen_once_by_its_target(monkeypatch: pytest.MonkeyPatch) -> None:
    """A stationary object's run gets a World (the plan passes STATIONARY itself, no
    dataclass == per run), whose hot path has nothing of a target; a moving one's a MovingWorld."""
    from aebcheck.model import load_model
    from aebcheck.sim import run

    plan = run.plan_for(load_model(str(Path(__file__).resolve().parents[1] / "models" / "aeb_highway_baseline.yaml")))
    assert plan.target is physics.STATIONARY
    made: list[World] = []
    monkeypatch.setattr(run, "World", lambda *args: made.append(World(*args)) or made[-1])
    run.run_row(plan, 1, 0)
    assert [type(w) for w in made] == [World] and not made[0].moving
    assert MovingWorld(Target(10.0), 0, 50.0, 20.0, 4.0, 600 * MS).moving


def test_stationary_world_keeps_its_floats() -> None:
    a, b = World(100 * MS, 160.44, 30.0, 4.0, 600 * MS), MovingWorld(Target(), 100 * MS, 160.44, 30.0, 4.0, 600 * MS)
    for w in (a, b):
        w.brake(1400 * MS)
    for t in (0, 1000 * MS, 1700 * MS, 2000 * MS, 9000 * MS):
        assert a.state(t) == b.state(t) and a.closing_speed(t) == a.speed(t)


@settings(max_examples=40, deadline=None)
@given(
    d0=st.floats(5.0, 150.0),
    v0=st.floats(5.0, 40.0),
    onset=st.one_of(st.none(), st.floats(0.0, 10.0)),
    u=st.floats(0.0, 30.0),
    decel=st.floats(0.0, 8.0),
)
@example(d0=5.0, v0=5.0, onset=None, u=1.0, decel=3e-214)  # a piece 1e214 s long: bisection to the end
def test_encounter_agrees_with_the_sampled_gap(
    d0: float, v0: float, onset: float | None, u: float, decel: float
) -> None:
    """The contact and the least gap against the world's gap on a 1 ms grid."""
    target = Target(min(u, v0), decel)
    e = encounter(d0, v0, onset, 4.0, 0.6, target)
    ns = 1_000_000_000
    w = MovingWorld(target, 0, d0, v0, 4.0, 600 * MS)
    if onset is not None:
        w.brake(round(onset * ns))
    # an ego at rest hits nothing (the object never comes back): no creeping 1e-15 m/s of rounding
    assert e.contact_s is None or e.ego_speed > 1e-9
    end = min(60.0, e.contact_s if e.contact_s is not None else 60.0)
    gaps = [w.gap(k * MS) for k in range(0, int(end * 1000))]
    if e.contact_s is not None and e.contact_s >= 60.0:  # a slow closing in: none within the minute
        assert min(gaps) > -1e-6
    elif e.contact_s is not None:
        assert min(gaps, default=d0) > -1e-6  # nothing earlier
        assert w.gap(round(e.contact_s * ns)) == pytest.approx(0.0, abs=1e-5)
        assert e.impact_speed == pytest.approx(w.closing_speed(round(e.contact_s * ns)), abs=1e-5)
    else:
        assert min(gaps) >= e.min_gap - 1e-6
        assert min(gaps) == pytest.approx(e.min_gap, abs=0.05)  # the least gap lies within the minute
