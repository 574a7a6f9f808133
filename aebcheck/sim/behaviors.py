"""The behavior library: what a function's job does (``docs/semantics.md``).

Names and parameters are those of :mod:`aebcheck.model.behaviors`. A behavior is
instantiated per run. The engine calls :meth:`Behavior.job` at each activation:
it reads ``self.inputs`` (the reader's view of each input's last-is-best
register; None until a value has arrived) and returns the value to publish, or
None for a job without a result (nothing is published, the registers keep their
values). Events are recorded with ``self.engine.note(event)``.

Values: a detection is ``(t_meas_ns, d_meas)``; a track ``(tau_ns, ttr_s)``; a
warning or brake request ``True``.
"""

from __future__ import annotations

import math

from aebcheck import physics
from aebcheck.model.behaviors import BEHAVIORS
from aebcheck.sim.draws import UniformBlock
from aebcheck.sim.world import World


class Behavior:
    """Base: ``wake`` and ``retired`` let the engine skip jobs without effect.

    ``rng`` is the function's :class:`aebcheck.sim.draws.Stream` (purpose
    ``BEHAVIOR``, materialised only when drawn from) if the class is ``random``,
    else None.

    Periodic functions: ``wake(t)`` returns the earliest instant ``>= t`` at which
    a job can have an effect *whatever arrives meanwhile* (default ``t``), or None:
    no job can have an effect until an input arrives. Triggered functions, called
    right after an arrival at ``t``: None if a job reading the current inputs would
    have no effect (allowed only for behaviors where a second job at the same
    instant with the same inputs has no effect after a first one did, e.g.
    one-shot assessments). ``retired`` True: no later job can have an effect (a
    behavior, periodic or triggered, that retires must override ``wake``: the engine consults
    neither for behaviors that keep the default). All must be exact; the
    engine's plain path ignores them.
    """

    arity = 1  # number of inputs: set from the model layer's BehaviorSpec.inputs below
    retired = False
    random = False  # it draws random numbers: it gets a stream (else ``rng`` is None)
    #: uniforms of its stream worth computing ahead per run (a multiple of 4;
    #: :func:`aebcheck.sim.draws.prefetch`); more are drawn on demand, same values
    uniforms_ahead = 0
    #: periodic behaviors: once ``wake(t)`` returns ``t``, every later ``wake(t')``
    #: returns ``t'`` and the behavior never retires (so the engine stops asking)
    stays_awake = False

    def __init__(self, params, world: World, rng):
        self.inputs = [None] * self.arity
        self.world = world
        self.engine = None

    def wake(self, t: int) -> int | None:
        return t

    def job(self, t: int):  # pragma: no cover - interface
        raise NotImplementedError


class TruncatedExponentialSensor(Behavior):
    """One Bernoulli draw per sample: detected iff ``u < p(d)``, ``u`` uniform on
    [0, 1) from the function's stream, ``p`` = :func:`physics.detection_probability`
    with ``lam = -ln p_at_max``. A sample with ``p = 0`` (beyond ``r_max``) draws
    nothing. Events: ``sample`` (first sample with p > 0), ``detection`` (first
    successful sample)."""

    random = True
    uniforms_ahead = 16  # one per sample in range: 1.6 s at 10 Hz
    stays_awake = True  # awake from t0 on, never retires

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.r_g, self.r_max = float(params["r_g"]), float(params["r_max"])
        self.lam = physics.detection_lambda(float(params["p_at_max"]))
        self.u = UniformBlock(rng)
        self.sampled = self.detected = False

    def wake(self, t):
        # before t0 the ego is at constant speed, so d > r_max and p = 0
        return t if t >= self.world.t0 else self.world.t0

    def job(self, t):
        world = self.world
        # world.gap(t), inline before brake onset (hot path)
        d = world.r_max - world.v0 * ((t - world.t0) / 1e9) if world.onset is None else world.gap(t)
        p = physics.detection_probability(d, self.r_g, self.r_max, self.lam)
        if p <= 0.0:
            return None
        if not self.sampled:
            self.sampled = True
            self.engine.note("sample")
        if self.u.next() < p:
            if not self.detected:
                self.detected = True
                self.engine.note("detection")
            return (t, d)
        return None


class ForwardDetection(Behavior):
    """Forwards the detection it reads (sample timestamp and measured distance).
    Event ``object``: the first job that forwards one."""

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.forwarded = False

    def job(self, t):
        det = self.inputs[0]
        if det is None:
            return None
        if not self.forwarded:
            self.forwarded = True
            self.engine.note("object")
        return det


class ConstantSpeedPrediction(Behavior):
    """At activation ``tau``, with detection ``(t_m, d_m)`` and ego speed ``v(tau)``:
    ``d_pred = d_m - v (tau + h - t_m)``, ``TTR = (d_pred - s_stop(v)) / v``
    (:func:`physics.time_to_react`). The track persists once detected (the register
    keeps the last detection). Event ``track``: the first job with a track."""

    stays_awake = True  # the register keeps the detection; never retires

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.h = int(params["horizon"])
        self.a, self.t_r = world.a, world.t_r  # the vehicle's braking profile
        self.tracked = False
        self._v, self._s_stop = None, 0.0  # s_stop(v) of the last speed seen

    def wake(self, t):
        return None if self.inputs[0] is None else t

    def job(self, tau):
        det = self.inputs[0]
        if det is None:
            return None
        t_m, d_m = det
        world = self.world
        v = world.v0 if world.onset is None else world.speed(tau)
        if v > 0.0:
            d_pred = d_m - v * ((tau + self.h - t_m) / 1e9)
            if v != self._v:
                self._v, self._s_stop = v, physics.stopping_distance(v, self.a, self.t_r)
            ttr = (d_pred - self._s_stop) / v  # physics.time_to_react, s_stop cached
        else:
            ttr = math.inf  # at rest: nothing to react to
        if not self.tracked:
            self.tracked = True
            self.engine.note("track")
        return (tau, ttr)


class Assessment(Behavior):
    """Fires once, at its first job reading a track with ``TTR < threshold``; the
    event (``warning`` or ``brake_request``) is that job's; it publishes ``True``."""

    event = ""

    def __init__(self, params, world, rng):
        super().__init__(params, world, rng)
        self.threshold = int(params["threshold"]) / 1e9

    def wake(self, t):
        track = self.inputs[0]
        return None if self.retired or track is None or not track[1] < self.threshold else t

    def job(self, t):
        track = self.inputs[0]
        if self.retired or track is None or not track[1] < self.threshold:
            return None
        self.retired = True
        self.engine.note(self.event)
        return True


class WarningAssessment(Assessment):
    event = "warning"


class CollisionAssessment(Assessment):
    event = "brake_request"


class TwoPhaseBrake(Behavior):
    """Brake onset at the output of its first job that reads a brake request (with
    execution time 0: that activation). Then the closed-form profile: events
    ``brake_onset``, ``full_deceleration`` (onset + t_response), ``standstill``
    (t3 + t_const(v0), nearest ns)."""

    def wake(self, t):
        return None if self.inputs[0] is None else t

    def job(self, t):
        if self.retired or self.inputs[0] is None:
            return None
        self.retired = True
        engine = self.engine
        onset = engine.output_time()
        t3, t4 = self.world.brake(onset)
        engine.note("brake_onset")
        engine.note("full_deceleration", t3)
        engine.note("standstill", t4)
        return True


#: behavior name -> implementation (names as in :data:`aebcheck.model.behaviors.BEHAVIORS`)
LIBRARY: dict[str, type[Behavior]] = {
    "sensor.truncated_exponential": TruncatedExponentialSensor,
    "detection.forward": ForwardDetection,
    "prediction.constant_speed": ConstantSpeedPrediction,
    "assessment.warning": WarningAssessment,
    "assessment.collision": CollisionAssessment,
    "actuation.two_phase_brake": TwoPhaseBrake,
}

# The interface (parameters, events, number of inputs) is declared once, in the model layer.
for _name, _cls in LIBRARY.items():
    _cls.arity = BEHAVIORS[_name].inputs
