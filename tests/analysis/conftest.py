"""Synthetic batches for the analysis tests: columns written by hand, no simulation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from aebcheck.model import types as t
from aebcheck.model.build import build_model
from aebcheck.sim.trace import NEVER, Batch

MODELS = Path(__file__).resolve().parents[2] / "models"


def make_batch(
    times: dict[str, list[int]], speed: dict[str, list[float]] | None = None, gap: dict[str, list[float]] | None = None
) -> Batch:
    """A batch with one column per step of ``times`` (NEVER allowed); speed and
    gap default to NaN where a step never occurred and 0 otherwise."""
    ids = tuple(times)
    n = len(next(iter(times.values())))
    tm = np.array([times[s] for s in ids], dtype=np.int64).T.reshape(n, len(ids))
    never = tm == NEVER

    def cols(values: dict[str, list[float]] | None) -> np.ndarray:
        out = np.zeros((n, len(ids)))
        for j, sid in enumerate(ids):
            if values and sid in values:
                out[:, j] = values[sid]
        out[never] = np.nan
        return out

    return Batch(
        ids, np.arange(n, dtype=np.int64), np.full(n, 30.0), tm, cols(speed), cols(gap), np.ones(n, dtype=np.int64)
    )


def baseline_model() -> t.Model:
    path = MODELS / "aeb_highway_baseline.yaml"
    with open(path, encoding="utf-8") as fh:
        return build_model(yaml.safe_load(fh), source=str(path), sha256="0" * 64)


MS = 1_000_000


def baseline_batch(model: t.Model, n: int = 2000, seed: int = 7) -> Batch:
    """Runs shaped like the case study, with a known cause: the warning comes
    at acquisition + 70 ms but not before 500 ms, brake onset is at 1300 ms, so
    the warning lead time t2 - t1 falls below 800 ms exactly when the object is
    acquired later than 430 ms (an ACQ-BUDGET violation beyond 450 ms)."""
    rng = np.random.default_rng(seed)
    acq = rng.integers(0, 900, n) * MS
    warned = np.maximum(acq + 70 * MS, 500 * MS)
    onset = np.full(n, 1300 * MS)
    full, stop = onset + 600 * MS, onset + 7800 * MS
    times = {
        "in_range": np.zeros(n),
        "acquired": acq,
        "detected": acq + 10 * MS,
        "tracking": acq + 20 * MS,
        "predicted": acq + 50 * MS,
        "warned": warned,
        "assessing": onset - 20 * MS,
        "brake_requested": onset - 10 * MS,
        "brake_onset": onset,
        "full_deceleration": full,
        "standstill": stop,
    }
    speed = {"brake_onset": np.full(n, 30.0), "full_deceleration": np.full(n, 28.8), "standstill": np.zeros(n)}
    gap = {"standstill": rng.uniform(0.0, 2.7, n)}
    realizes = dict(model.chain("ec_white_box").realizes)
    for bb, wb in realizes.items():  # black-box steps carry their realization's values
        times[bb] = times[wb]
        if wb in speed:
            speed[bb] = speed[wb]
        if wb in gap:
            gap[bb] = gap[wb]
    return make_batch({k: list(v) for k, v in times.items()}, speed, gap)


@pytest.fixture
def baseline() -> t.Model:
    return baseline_model()


@pytest.fixture
def baseline_runs(baseline) -> Batch:
    return baseline_batch(baseline)


@pytest.fixture
def batch_of():
    """The :func:`make_batch` factory (fixtures, since test modules cannot
    import a conftest reliably when several exist)."""
    return make_batch
