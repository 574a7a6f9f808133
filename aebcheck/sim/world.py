"""The scenario of one run: the ego vehicle approaching a stationary object.

Times are integer ns since the start of the run, distances m, speeds m/s.
``t0`` is the instant the object is at ``d0``, the largest maximum range of the
range sources (the step ``object_in_range``):
before brake onset ``gap(t) = d0 - v0 (t - t0)``; from brake onset ``t_b`` on,
``gap(t) = gap(t_b) - s(t - t_b)`` with ``s`` the two-phase braking profile of
:func:`aebcheck.physics.braking_state`. At the profile's break points the state is
taken from the closed forms themselves, so that recorded numbers sit exactly on
their limits: at ``t3 = t_b + t_response`` speed ``v_rem`` and gap
``gap(t_b) - s_response``; from ``t4`` on speed 0 and gap ``gap(t_b) - s_stop(v0)``.
"""

from __future__ import annotations

from aebcheck import physics


class World:
    """Ego state over time; :meth:`brake` starts the two-phase profile once."""

    __slots__ = ("a", "d0", "gap_onset", "onset", "t0", "t3", "t4", "t_r", "t_r_ns", "v0")

    def __init__(self, t0_ns: int, d0: float, v0: float, a_const: float, t_response_ns: int):
        self.t0, self.d0, self.v0, self.a = t0_ns, d0, v0, a_const
        self.t_r_ns, self.t_r = t_response_ns, t_response_ns / 1e9
        self.onset: int | None = None
        self.t3 = self.t4 = 0  # end of the ramp and standstill: meaningful once onset is set
        self.gap_onset = 0.0

    def brake(self, onset_ns: int) -> tuple[int, int]:
        """Start braking at ``onset_ns``; returns ``(t3, t4)``: end of the ramp
        (onset + t_response) and standstill (t3 + t_const rounded to the nearest ns)."""
        if self.onset is None:
            self.gap_onset = self.gap(onset_ns)
            self.onset = onset_ns
            self.t3 = onset_ns + self.t_r_ns
            self.t4 = self.t3 + round(physics.constant_time(self.v0, self.a, self.t_r) * 1e9)
        return self.t3, self.t4

    def gap(self, t_ns: int) -> float:
        """Distance to the object at ``t_ns`` [m] (negative: the ego has hit it)."""
        return self.state(t_ns)[1]

    def speed(self, t_ns: int) -> float:
        return self.state(t_ns)[0]

    def state(self, t_ns: int) -> tuple[float, float]:
        """``(speed, gap)`` at ``t_ns``, exact at the profile's break points."""
        if self.onset is None or t_ns <= self.onset:
            return self.v0, self.d0 - self.v0 * ((t_ns - self.t0) / 1e9)
        v, a, t_r = self.v0, self.a, self.t_r
        if t_ns >= self.t4:
            return 0.0, self.gap_onset - physics.stopping_distance(v, a, t_r)
        if t_ns == self.t3:
            return physics.remaining_speed(v, a, t_r), self.gap_onset - physics.response_distance(v, a, t_r)
        s, speed = physics.braking_state((t_ns - self.onset) / 1e9, v, a, t_r)
        return speed, self.gap_onset - s
