"""Models for the simulation tests: the shipped baseline and variants of it."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
import yaml

from aebcheck.model import types as t
from aebcheck.model.build import build_model

MODELS = Path(__file__).resolve().parents[2] / "models"


def load_baseline() -> t.Model:
    with open(MODELS / "aeb_highway_baseline.yaml", encoding="utf-8") as fh:
        return build_model(yaml.safe_load(fh), source=str(MODELS / "aeb_highway_baseline.yaml"))


def replace_function(model: t.Model, fid: str, **changes) -> t.Model:
    """``model`` with function ``fid`` changed (``dataclasses.replace``)."""
    return dataclasses.replace(
        model, functions=tuple(dataclasses.replace(f, **changes) if f.id == fid else f for f in model.functions)
    )


def with_params(model: t.Model, fid: str, **params) -> t.Model:
    f = model.function(fid)
    return replace_function(model, fid, params={**f.params, **params})


def sensor_20hz(model: t.Model) -> t.Model:
    return replace_function(model, "data_acquisition", activation=t.Periodic(50_000_000, t.UniformTime(0, 49_999_999)))


def literal(model: t.Model) -> t.Model:
    """h = 0: the paper's literal trigger rule (models/aeb_highway_literal.yaml)."""
    return with_params(model, "trajectory_prediction", horizon=0)


@pytest.fixture(scope="session")
def baseline() -> t.Model:
    return load_baseline()


@pytest.fixture(scope="session")
def baseline_20hz(baseline) -> t.Model:
    return sensor_20hz(baseline)


@pytest.fixture(scope="session")
def baseline_literal(baseline) -> t.Model:
    return literal(baseline)


@pytest.fixture
def own_pools(monkeypatch):
    """The process pools that ``simulate`` creates for itself, recorded as they are
    made (a test reads a pool's ``_processes`` while its workers run)."""
    import concurrent.futures as cf

    import aebcheck.sim.montecarlo as mc

    pools: list = []

    class Recorded(cf.ProcessPoolExecutor):
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            pools.append(self)

    monkeypatch.setattr(mc.cf, "ProcessPoolExecutor", Recorded)
    return pools
