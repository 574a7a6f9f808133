"""``detection``: ``to`` must occur no later than ``within_ns`` after ``from``.

Its violation rate is the probability of *no* detection within the time, the
paper's DET ERROR RATE. Differs from a latency constraint in intent (a
probabilistic quality target) and in formal notation; a run whose ``to`` never
occurred (never detected) has the value +inf.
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
)
from aebcheck.model.units import format_ns


@dataclass(frozen=True)
class DetectionConstraint:
    """``to_step`` must occur no later than ``within_ns`` after ``from_step``."""

    from_step: str
    to_step: str
    within_ns: int
    kind: Literal["detection"] = "detection"


class Detection(ConstraintKind[DetectionConstraint]):
    name = "detection"
    type = DetectionConstraint
    fields = (
        FROM,
        TO,
        Field(
            name="within",
            role="bound",
            phrase="the time within which 'to' must follow 'from'",
            value=Value("to must occur no later than this after from", "time", "800 ms"),
            required=True,
        ),
    )

    def build(self, fields: Reader) -> DetectionConstraint:
        return DetectionConstraint(fields.word("from"), fields.word("to"), fields.time_ns("within"))

    def steps(self, c: DetectionConstraint) -> tuple[str, ...]:
        return (c.from_step, c.to_step)

    def check(self, c: DetectionConstraint) -> tuple[tuple[str, str], ...]:
        return ()  # one required bound: nothing to relate

    def quantity(self, c: DetectionConstraint) -> MeasuredQuantity:
        return MeasuredQuantity("latency", "ms")

    def formal(self, c: DetectionConstraint) -> str:
        # the bounded quantity is the probability of no detection in time
        return f"P({c.to_step} - {c.from_step} > {format_ns(c.within_ns)})"

    def limits(self, c: DetectionConstraint) -> tuple[float | None, float | None]:
        return None, c.within_ns / NS_PER_MS

    def measure(self, c: DetectionConstraint, steps: Sequence[StepColumns]) -> Measured:
        import numpy as np

        start, end = steps
        lat, missing = interval_ns(start, end)
        never_came = start.occurred & ~end.occurred
        violated = missing | (lat > c.within_ns)
        values = np.where(never_came, np.inf, np.where(missing, np.nan, lat / NS_PER_MS))
        return Measured(values, violated, missing, exact=True)

    def shown(self, c: DetectionConstraint) -> Shown:
        return Shown(from_step=c.from_step, to_step=c.to_step, within=self.limits(c)[1])

    def term(self, shown: Mapping[str, Any], quantity: str) -> str:
        return f"{quantity} {shown.get('to')} \u2212 {shown.get('from')}"

    def allowed(self, shown: Mapping[str, Any]) -> tuple[float | None, float | None]:
        return None, shown.get("within")


KIND = Detection()
