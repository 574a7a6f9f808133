"""Accepted ranges of the physical quantities (aebcheck.model.ranges): a physically
absurd value is an error at its position, naming the range; the values at the
limits and every shipped model are accepted."""

from __future__ import annotations

from pathlib import Path

import pytest

from aebcheck.model import check_model
from aebcheck.model.ranges import RANGES, out_of_range

ROOT = Path(__file__).resolve().parents[2]
ACQ = "activation: {periodic: {frequency: 10 Hz, phase: random}}"

ABSURD = [
    # (old, new, the value as the message quotes it, the accepted range it names)
    (
        "radar_to_adas: {from: radar, to: adas_ecu, latency: 0 ms}",
        "radar_to_adas: {from: radar, to: adas_ecu, latency: 9e9 s}",
        "'9e9 s'",
        "link latency: at most 1 h",
    ),
    (ACQ, "activation: {periodic: {period: 1e9 s, phase: random}}", "'1e9 s'", "activation period: 1 us to 1 h"),
    (
        ACQ,
        "activation: {periodic: {frequency: 1e-9 Hz, phase: random}}",
        "'1e-9 Hz' (a period of 1e+09 s)",
        "activation period: 1 us to 1 h",
    ),
    (
        ACQ,
        "activation: {periodic: {frequency: 2000 kHz, phase: random}}",
        "'2000 kHz' (a period of 5e-07 s)",
        "activation period: 1 us to 1 h",
    ),
    ("braking: {a_const: 4 m/s^2", "braking: {a_const: 1e-12 m/s^2", "'1e-12 m/s^2'", "a_const: 0.1 m/s^2 to 50 m/s^2"),
    ("ego: {speed: 30 m/s}", "ego: {speed: 3e8 m/s}", "'3e8 m/s'", "ego speed: at most 150 m/s"),
    ("ego: {speed: 30 m/s}", "ego: {speed: {choice: {values: [30 m/s, 200 m/s]}}}", "'200 m/s'", "at most 150 m/s"),
    (
        "constraint: {kind: detection, from: in_range, to: acquired, within: 450 ms}",
        "constraint: {kind: detection, from: in_range, to: acquired, within: 2 h}",
        "'2 h'",
        "time limit: -1 h to 1 h",
    ),
]


@pytest.mark.parametrize("old, new, quoted, accepted", ABSURD, ids=[a[1][:40] for a in ABSURD])
def test_an_absurd_value_is_an_error_at_its_position_with_the_range(variant, old, new, quoted, accepted):
    path, text, model, problems = variant(old, new)
    assert model is None
    value = quoted.split("'")[1]
    (problem,) = [p for p in problems if "accepted range" in p.message]
    at = text.index(new) + new.index(value)
    assert (problem.path, problem.line, problem.col) == (path, text[:at].count("\n") + 1, at - text.rfind("\n", 0, at))
    assert quoted in problem.message and accepted in problem.message, problem.message


@pytest.mark.parametrize(
    "old, new",
    [
        (ACQ, "activation: {periodic: {period: 1 h, phase: random}}"),
        (ACQ, "activation: {periodic: {frequency: 1000 kHz, phase: random}}"),
        ("braking: {a_const: 4 m/s^2", "braking: {a_const: 0.1 m/s^2"),
        ("ego: {speed: 30 m/s}", "ego: {speed: 150 m/s}"),
        ("params: {horizon: 90 ms}", "params: {horizon: 1 h}"),
    ],
)
def test_the_limits_themselves_are_accepted(variant, old, new):
    _, _, _model, problems = variant(old, new)
    assert not [p for p in problems if "accepted range" in p.message], [str(p) for p in problems]


def test_every_shipped_and_test_model_lies_inside_the_ranges():
    paths = sorted((ROOT / "models").glob("*.yaml")) + sorted((ROOT / "tests").rglob("*.yaml"))
    for path in paths:
        _model, problems = check_model(path)
        assert not [p for p in problems if "accepted range" in p.message], path


def test_every_range_reads_and_its_bounds_are_ordered():
    from aebcheck.model.ranges import _si

    for r in RANGES:
        lo, hi = _si(r.lo), _si(r.hi)
        assert hi is not None and (lo is None or lo < hi), r
    assert out_of_range({"links": {"a": {"latency": {"uniform": {"min": "0 s", "max": "2 h"}}}}}) == [
        (
            "/links/a/latency/uniform/max",
            "links.a.latency.uniform.max: '2 h' is outside the accepted range of a "
            "link latency: at most 1 h (no step of a driver-assistance function takes an hour)",
        )
    ]


@pytest.mark.parametrize(
    "old, new, pointer",
    [
        ("params: {horizon: 90 ms}", "params: {horizon: 1e9 s}", "/params/horizon"),
        ("params: {r_g: 136.44 m, r_max: 160.44 m}", "params: {r_g: 136.44 m, r_max: 20 km}", "/params/r_max"),
        ("params: {threshold: 0.8 s}", "params: {threshold: 2 h}", "/params/threshold"),
    ],
)
def test_a_behavior_parameter_out_of_its_declared_range_is_an_error_at_it(variant, old, new, pointer):
    # a behavior's parameters are bounded by its own declaration (aebcheck/behaviors/),
    # not by the model-wide table, so a plugin's parameters get the same check
    _, _, model, problems = variant(old, new)
    assert model is None
    (problem,) = [p for p in problems if "must lie in" in p.message]
    assert problem.pointer.endswith(pointer), str(problem)
