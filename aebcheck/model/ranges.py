"""Accepted ranges of the model's physical quantities (docs/model-format.md, "Limits").

A value outside its range is physically absurd for a driver-assistance function
(a link latency of 9e9 s, an ego speed of 3e8 m/s, a_const of 1e-12 m/s^2) and
would make the simulation or the analysis explode; it is an error at the value's
position, naming the accepted range. The ranges are generous: every shipped model
and every test model lies well inside them. Signs and orderings (not negative,
r_g < r_max, a phase within its period) are checked elsewhere, with their own
messages; here only the magnitudes.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction

from aebcheck.model.problems import dotted, pointer
from aebcheck.model.units import UNITS, UnitError, parse_quantity


@dataclass(frozen=True)
class Range:
    """``lo <= value <= hi`` (quantities as written, ``None``: no bound here) for the
    values at ``where`` (JSON pointers, ``*`` for any key or index) of ``dimension``
    (a units dimension, or ``period``: a time, or a frequency taken as its period)."""

    quantity: str
    dimension: str
    lo: str | None
    hi: str | None
    where: tuple[str, ...]
    why: str


def _dist(ptr: str) -> tuple[str, ...]:
    """A time distribution's values: a time, or ``{uniform: {min, max}}``."""
    return ptr, ptr + "/uniform/*"


_EGO = "/scenario/ego/speed"
_LIMIT = "/requirements/*/constraint/"
_STEP = "no step of a driver-assistance function takes an hour"

RANGES: tuple[Range, ...] = (
    Range("a link latency", "time", None, "1 h", _dist("/links/*/latency"), _STEP),
    Range("an execution time", "time", None, "1 h", _dist("/functions/*/execution"), _STEP),
    Range(
        "an activation period",
        "period",
        "1 us",
        "1 h",
        ("/functions/*/activation/periodic/period", "/functions/*/activation/periodic/frequency"),
        "1 MHz down to once an hour",
    ),
    Range(
        "the ego speed",
        "speed",
        None,
        "150 m/s",
        (_EGO, _EGO + "/uniform/*", _EGO + "/normal/*", _EGO + "/choice/values/*"),
        "faster than any road vehicle, 540 km/h",
    ),
    Range(
        "a_const",
        "acceleration",
        "0.1 m/s^2",
        "50 m/s^2",
        ("/vehicle/braking/a_const",),
        "emergency braking between 0.01 g and 5 g",
    ),
    Range("a brake response time", "time", None, "1 h", ("/vehicle/braking/t_response",), _STEP),
    Range("the simulated time per run", "time", None, "1 h", ("/simulation/horizon",), _STEP),
    Range("a time limit", "time", "-1 h", "1 h", (_LIMIT + "min", _LIMIT + "max", _LIMIT + "within"), _STEP),
    Range("a deceleration limit", "acceleration", "-50 m/s^2", "50 m/s^2", (_LIMIT + "min",), "beyond 5 g"),
    Range("a distance limit", "length", "-10 km", "10 km", (_LIMIT + "min", _LIMIT + "max"), "beyond any sensor range"),
    Range(
        "a speed limit",
        "speed",
        "-150 m/s",
        "150 m/s",
        (_LIMIT + "min", _LIMIT + "max"),
        "faster than any road vehicle",
    ),
)

_ALL_DIMENSIONS = tuple(UNITS)


def _si(text: str | None) -> Fraction | None:
    return None if text is None else parse_quantity(text, _ALL_DIMENSIONS).value


def _at(data: object, parts: list[str], ptr: str = "") -> Iterator[tuple[str, object]]:
    """``(pointer, value)`` of every value of ``data`` at the path ``parts`` (``*``: any)."""
    if not parts:
        yield ptr, data
        return
    head, rest = parts[0], parts[1:]
    if isinstance(data, dict):
        for key in data if head == "*" else [head] if head in data else []:
            yield from _at(data[key], rest, ptr + pointer(key))
    elif isinstance(data, list) and head == "*":
        for i, item in enumerate(data):
            yield from _at(item, rest, ptr + pointer(i))


def _within(value: Fraction, r: Range) -> bool:
    lo, hi = _si(r.lo), _si(r.hi)
    return (lo is None or value >= lo) and (hi is None or value <= hi)


def _span(r: Range) -> str:
    if r.lo is None:
        return f"at most {r.hi}"
    return f"{r.lo} to {r.hi}"


def out_of_range(document: object) -> list[tuple[str, str]]:
    """``(pointer, message)`` for every quantity of the composed ``document`` outside its
    :data:`RANGES` (values that are not quantities of the range's dimension are skipped:
    the schema has judged them)."""
    found: list[tuple[str, str]] = []
    for r in RANGES:
        dims = ("time", "frequency") if r.dimension == "period" else (r.dimension,)
        for where in r.where:
            for ptr, text in _at(document, where.split("/")[1:]):
                if not isinstance(text, str):
                    continue
                try:
                    q = parse_quantity(text, dims)
                except UnitError:
                    continue
                value = 1 / q.value if q.dimension == "frequency" and q.value > 0 else q.value
                if not _within(value, r):
                    shown = f" (a period of {float(value):g} s)" if q.dimension == "frequency" else ""
                    found.append(
                        (
                            ptr,
                            f"{dotted(ptr)}: {text!r}{shown} is outside the accepted range of "
                            f"{r.quantity}: {_span(r)} ({r.why})",
                        )
                    )
    return found
