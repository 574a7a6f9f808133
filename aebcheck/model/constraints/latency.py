"""``latency``: ``min_ns <= t(to) - t(from) <= max_ns`` (either bound optional).

Compared exactly on integer nanoseconds; shown in ms. Also the kind of every budget
that enters a budget sum (:mod:`aebcheck.model.budgets`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from aebcheck.model.constraints.base import (
    FROM,
    NS_PER_MS,
    TO,
    ConstraintKind,
    Field,
    Measured,
    MeasuredQuantity,
    Reader,
    Shown,
    StepColumns,
    Value,
    interval_ns,
    min_max_problems,
)
from aebcheck.model.units import format_ns


@dataclass(frozen=True, kw_only=True)
class LatencyConstraint:
    """``min_ns <= t(to_step) - t(from_step) <= max_ns`` (either bound optional)."""

    from_step: str
    to_step: str
    min_ns: int | None = None
    max_ns: int | None = None
    kind: Literal["latency"] = "latency"


def _ms(ns: int | None) -> float | None:
    return None if ns is None else ns / NS_PER_MS


class Latency(ConstraintKind[LatencyConstraint]):
    name = "latency"
    type = LatencyConstraint
    fields = (
        FROM,
        TO,
        Field(
            name="min",
            role="bound",
            phrase="lower bound",
            value=Value("lower bound of t(to) - t(from)", "time", "800 ms"),
            detail="a time",
        ),
        Field(
            name="max",
            role="bound",
            phrase="upper bound",
            value=Value("upper bound of t(to) - t(from)", "time", "800 ms"),
            detail="a time",
        ),
    )

    def build(self, fields: Reader) -> LatencyConstraint:
        return LatencyConstraint(
            from_step=fields.word("from"),
            to_step=fields.word("to"),
            min_ns=fields.time_ns("min") if "min" in fields else None,
            max_ns=fields.time_ns("max") if "max" in fields else None,
        )

    def steps(self, c: LatencyConstraint) -> tuple[str, ...]:
        return (c.from_step, c.to_step)

    def check(self, c: LatencyConstraint) -> tuple[tuple[str, str], ...]:
        return min_max_problems(self.name, c.min_ns, c.max_ns)

    def quantity(self, c: LatencyConstraint) -> MeasuredQuantity:
        return MeasuredQuantity("latency", "ms")

    def formal(self, c: LatencyConstraint) -> str:
        term = f"{c.to_step} - {c.from_step}"
        lo = None if c.min_ns is None else format_ns(c.min_ns)
        hi = None if c.max_ns is None else format_ns(c.max_ns)
        if lo is not None and hi is not None:
            return f"{lo} <= {term} <= {hi}"
        return f"{term} >= {lo}" if lo is not None else f"{term} <= {hi}"

    def limits(self, c: LatencyConstraint) -> tuple[float | None, float | None]:
        return _ms(c.min_ns), _ms(c.max_ns)

    def measure(self, c: LatencyConstraint, steps: Sequence[StepColumns]) -> Measured:
        import numpy as np

        lat, missing = interval_ns(steps[0], steps[1])
        violated = missing.copy()
        if c.min_ns is not None:
            violated |= lat < c.min_ns  # exact: integer ns
        if c.max_ns is not None:
            violated |= lat > c.max_ns
        return Measured(np.where(missing, np.nan, lat / NS_PER_MS), violated, missing, exact=True)

    def shown(self, c: LatencyConstraint) -> Shown:
        lo, hi = self.limits(c)
        return Shown(from_step=c.from_step, to_step=c.to_step, min=lo, max=hi)

    def term(self, shown: Mapping[str, Any], quantity: str) -> str:
        return f"{quantity} {shown.get('to')} \u2212 {shown.get('from')}"

    def allowed(self, shown: Mapping[str, Any]) -> tuple[float | None, float | None]:
        return shown.get("min"), shown.get("max")


KIND = Latency()
