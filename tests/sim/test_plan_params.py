"""The plan hands each run's behaviors their parameters: copied once, read-only."""

from __future__ import annotations

from types import MappingProxyType

import pytest

from aebcheck.sim.run import plan_for, run_row


def test_the_plan_copies_the_parameters_once_into_read_only_plain_dicts(baseline):
    plan = plan_for(baseline)
    assert len(plan.params) == len(baseline.functions)
    for params, f in zip(plan.params, baseline.functions, strict=True):
        assert type(params) is MappingProxyType and params == dict(f.params)
        with pytest.raises(TypeError):
            params["x"] = 1  # type: ignore[index]


def test_every_run_gives_its_behaviors_the_plan_s_parameters(baseline, monkeypatch):
    plan = plan_for(baseline)
    seen: list[tuple[type, object]] = []
    for cls in set(plan.behavior_types):
        original = cls.__init__

        def recording(self, params, world, rng, _original=original):
            seen.append((type(self), params))
            _original(self, params, world, rng)

        monkeypatch.setattr(cls, "__init__", recording)
    for run in range(3):
        run_row(plan, 5, run)
    assert len(seen) == 3 * len(plan.functions)
    for k, (cls, params) in enumerate(seen):
        assert cls is plan.behavior_types[k % len(plan.functions)]
        assert params is plan.params[k % len(plan.functions)]  # no copy per run
