"""``prediction.constant_speed``: trajectory prediction at constant ego speed, the
Time-To-React of the object (``docs/semantics.md`` section 3)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from aebcheck import physics
from aebcheck.behaviors.declaration import HOUR_NS, Declaration, Event, Input, Param, Params, Prediction, Range, Timing
from aebcheck.behaviors.runtime import Behavior, Stream, World
from aebcheck.behaviors.vectorised import BatchDraws, BatchWorld, Jobs, Output, first


def _ns(x: object) -> int:
    assert isinstance(x, int)
    return x


class ConstantSpeedPrediction(Behavior):
    """At activation ``tau``, with detection ``(t_m, d_m, w_m)`` (``w_m`` the closing speed
    then) and ego speed ``v(tau)``: the target keeps its measured speed ``u = v(t_m) - w_m``,
    so the closing speed is ``w = v(tau) - u``; ``d_pred = d_m - w (tau + h - t_m)``,
    ``TTR = (d_pred - D(w)) / w`` with ``D`` the distance to match the target's speed
    (:func:`physics.matching_distance`: ``s_stop(w)``, for a stationary object ``s_stop(v)``).
    A detection without ``w_m`` (a plugin's ``(t_m, d_m)``) is of a stationary object.
    The track persists once detected (the register keeps the last detection).
    Event ``track``: the first job with a track."""

    stays_awake = True  # the register keeps the detection; never retires

    def __init__(self, params: Mapping[str, object], world: World, rng: Stream | None) -> None:
        super().__init__(params, world, rng)
        self.h = _ns(params["horizon"])
        self.a, self.t_r = world.a, world.t_r  # the vehicle's braking profile
        self.tracked = False
        self._v: float | None = None
        self._s_stop = 0.0  # s_stop(v) of the last speed seen
        self._det: object = None  # the last detection read at constant ego speed
        self._seen = (0, 0.0, 0.0)  # and its (t_m, d_m, w)

    def wake(self, t: int) -> int | None:
        return None if self.inputs[0] is None else t

    def job(self, tau: int) -> tuple[int, float] | None:
        det = self.inputs[0]
        if det is None:
            return None
        world = self.world
        if det is self._det and world.onset is None:  # as at the job before (hot path)
            t_m, d_m, v = self._seen
        else:
            t_m, d_m = det[0], det[1]  # a detection (t_meas, d_meas[, v_rel]): the loader checks the kind
            # the target keeps its speed as measured, u = v(t_m) - v_rel (own speed then minus
            # the closing speed): w = v(tau) - u (exactly v(tau) for a stationary object, u = 0.0)
            if world.onset is None:  # constant ego speed: v(tau) = v(t_m) = v0, w the same at later jobs
                v = world.v0
                if len(det) > 2:
                    v = v - (v - det[2])
                self._det, self._seen = det, (t_m, d_m, v)
            else:
                v = world.speed(tau)
                if len(det) > 2:
                    v = v - (world.speed(t_m) - det[2])
            if not self.tracked:  # the first job with a detection comes here (none seen before)
                self.tracked = True
                self.engine.note("track")
        if v > 0.0:
            d_pred = d_m - v * ((tau + self.h - t_m) / 1e9)
            if v != self._v:
                self._v, self._s_stop = v, physics.matching_distance(v, self.a, self.t_r)
            ttr = (d_pred - self._s_stop) / v  # physics.time_to_react, the distance cached
        else:
            ttr = math.inf  # not closing in: nothing to react to
        return (tau, ttr)


def batch(params: Mapping[str, object], world: BatchWorld, draws: BatchDraws | None, jobs: Jobs) -> Output:
    """:class:`ConstantSpeedPrediction` over a batch of runs (before brake onset, so
    ``v = v0``): the same operations in the same order, element-wise."""
    import numpy as np

    t_m, d_m = jobs.value
    v = world.v0
    d_pred = d_m - v * ((jobs.t + _ns(params["horizon"]) - t_m) / 1e9)
    ttr = (d_pred - physics.stopping_distance(v, world.a, world.t_r)) / v
    ttr = np.where(v > 0.0, ttr, math.inf)
    publish = jobs.valid & jobs.has
    return Output(publish, (jobs.t, ttr), {"track": (first(publish), None)})


def horizon_ns(params: Params) -> int:
    return _ns(params["horizon"])


DECLARATION = Declaration(
    name="prediction.constant_speed",
    description="Trajectory prediction at constant speeds: predicts the object distance at "
    "activation + horizon and the Time-To-React TTR = (d_pred - D(w)) / w, w the closing speed, "
    "D(w) the distance to match the object's measured speed (s_stop(v) for a stationary object).",
    params=(Param("horizon", "time", "prediction horizon h", 0, range=Range(0.0, HOUR_NS)),),
    inputs=(Input("detection", "the last detection (t_meas, d_meas, v_rel)"),),
    publishes="track",
    events=(Event("track", "the first job with a track (a detection to predict from)", Timing.DATA),),
    role=Prediction(horizon_ns=horizon_ns),
    simulation=ConstantSpeedPrediction,
    batch=batch,
)
