"""The scenario of one run: the ego vehicle approaching the object ahead.

Times are integer ns since the start of the run, distances m, speeds m/s.
``t0`` is the instant the object is at ``d0`` (the largest maximum range of the range
sources, the step ``object_in_range``; for a braking target its headway, when it starts
braking). The target's displacement since t0 is :func:`aebcheck.physics.target_state`
(0 for a stationary object). Before brake onset ``gap(t) = d0 - v0 (t - t0) + x_T(t)``;
from brake onset ``t_b`` on, ``gap(t) = gap_ego(t_b) - s(t - t_b) + x_T(t)`` with ``s``
the two-phase braking profile of :func:`aebcheck.physics.braking_state`. At the
profile's break points the ego's state is taken from the closed forms themselves, so
that recorded numbers sit exactly on their limits: at ``t3 = t_b + t_response`` speed
``v_rem`` and ego gap ``gap_ego(t_b) - s_response``; from ``t4`` on speed 0 and ego gap
``gap_ego(t_b) - s_stop(v0)``. A stationary object adds nothing (the same floats as
before targets could move).
"""

from __future__ import annotations

from typing import Any

from aebcheck import physics


class World:
    """Ego state over time towards a stationary object; :meth:`brake` starts the
    two-phase profile once. A moving target's world is a :class:`MovingWorld` (the
    class is chosen once per run, so that the stationary object's hot path checks
    nothing of a moving one)."""

    __slots__ = ("a", "d0", "gap_onset", "moving", "onset", "t0", "t3", "t4", "t_in", "t_r", "t_r_ns", "v0")

    def __init__(
        self, t0_ns: int, d0: float, v0: float, a_const: float, t_response_ns: int, t_in_ns: int | None = None
    ) -> None:
        self.t0, self.d0, self.v0, self.a = t0_ns, d0, v0, a_const
        self.t_r_ns, self.t_r = t_response_ns, t_response_ns / 1e9
        #: the object moves (else it stands: gap and speed as before targets could move);
        #: a slot, which a behavior's hot path reads faster than a class attribute
        self.moving = False
        #: before it, the object is beyond the range sources (t0, or 0 when it starts in range)
        self.t_in = t0_ns if t_in_ns is None else t_in_ns
        self.onset: int | None = None
        self.t3 = self.t4 = 0  # end of the ramp and standstill: meaningful once onset is set
        self.gap_onset = 0.0

    def brake(self, onset_ns: int) -> tuple[int, int]:
        """Start braking at ``onset_ns``; returns ``(t3, t4)``: end of the ramp
        (onset + t_response) and standstill (t3 + t_const rounded to the nearest ns)."""
        if self.onset is None:
            self.gap_onset = World.state(self, onset_ns)[1]  # the ego's gap: d0 - its displacement
            self.onset = onset_ns
            self.t3 = onset_ns + self.t_r_ns
            self.t4 = self.t3 + round(physics.constant_time(self.v0, self.a, self.t_r) * 1e9)
        return self.t3, self.t4

    def gap(self, t_ns: int) -> float:
        """Distance to the object at ``t_ns`` [m] (negative: the ego has hit it)."""
        return self.state(t_ns)[1]

    def speed(self, t_ns: int) -> float:
        return self.state(t_ns)[0]

    def target_speed(self, t_ns: int) -> float:
        """The object's speed at ``t_ns`` [m/s] (0 for a stationary object)."""
        return 0.0

    def closing_speed(self, t_ns: int) -> float:
        """Relative speed ``v_ego - v_target`` at ``t_ns`` [m/s] (what a sensor measures)."""
        return self.speed(t_ns) - self.target_speed(t_ns)

    def state(self, t_ns: int) -> tuple[float, float]:
        """``(speed, gap)`` at ``t_ns``, exact at the profile's break points; the gap of a
        stationary object is ``d0`` minus the ego's displacement since t0."""
        if self.onset is None or t_ns <= self.onset:
            return self.v0, self.d0 - self.v0 * ((t_ns - self.t0) / 1e9)
        v, a, t_r = self.v0, self.a, self.t_r
        if t_ns >= self.t4:
            return 0.0, self.gap_onset - physics.stopping_distance(v, a, t_r)
        if t_ns == self.t3:
            return physics.remaining_speed(v, a, t_r), self.gap_onset - physics.response_distance(v, a, t_r)
        s, speed = physics.braking_state((t_ns - self.onset) / 1e9, v, a, t_r)
        return speed, self.gap_onset - s


class MovingWorld(World):
    """The ego towards a moving (or braking) target: the gap adds the target's
    displacement since t0 (:func:`aebcheck.physics.target_state`) to the ego's."""

    __slots__ = ("target",)

    def __init__(self, target: physics.Target, *args: Any, **kwargs: Any) -> None:
        """``target``, then :class:`World`'s arguments."""
        super().__init__(*args, **kwargs)
        self.target, self.moving = target, True

    def target_speed(self, t_ns: int) -> float:
        return physics.target_state((t_ns - self.t0) / 1e9, self.target)[1]

    def state(self, t_ns: int) -> tuple[float, float]:
        v, gap = World.state(self, t_ns)
        return v, gap + physics.target_state((t_ns - self.t0) / 1e9, self.target)[0]
