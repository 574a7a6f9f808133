"""Budget sums: do the white-box budgets along a path fit the end-to-end constraint?

For a requirement R with a latency ``max`` from step A to step B (black-box steps
resolved to the white-box steps that realize them), take the budgets that derive
from R and have a latency ``max``. Walk from A: take the budget whose ``from`` is
the current step (and whose ``to`` still leads to B); where none starts, the walk
follows the chain's causal dependencies to the nearest step where one does (or
to B): that stretch is an *unbudgeted segment*. The sum of the budgets taken is
compared with R's max; an unbudgeted segment has no bound, so a sum below the
max is necessary, not sufficient.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

from aebcheck.model.constraints import Span, latency_span
from aebcheck.model.graph import reachable
from aebcheck.model.types import Model, Requirement
from aebcheck.model.units import format_ns


@dataclass(frozen=True)
class Segment:
    """One stretch of the path; ``budget`` None means unbudgeted."""

    from_step: str
    to_step: str
    budget: str | None = None
    max_ns: int | None = None


@dataclass(frozen=True, kw_only=True)
class BudgetPath:
    """The budgets of ``requirement`` along the white-box path ``from_step`` -> ``to_step``."""

    requirement: str
    from_step: str
    to_step: str
    limit_ns: int  # the requirement's latency max
    segments: tuple[Segment, ...]

    @property
    def steps(self) -> tuple[str, ...]:
        return (self.from_step, *(s.to_step for s in self.segments))

    @property
    def sum_ns(self) -> int:
        return sum(s.max_ns for s in self.segments if s.max_ns is not None)

    @property
    def slack_ns(self) -> int:
        return self.limit_ns - self.sum_ns

    @property
    def exceeded(self) -> bool:
        return self.sum_ns > self.limit_ns

    @property
    def unbudgeted(self) -> tuple[Segment, ...]:
        return tuple(s for s in self.segments if s.budget is None)

    def describe(self) -> str:
        """``"budgets along a -> b -> c: sum 490 ms of 800 ms (slack 310 ms); unbudgeted segments: b -> c"``."""
        text = (
            f"budgets along {' -> '.join(self.steps)}: sum {format_ns(self.sum_ns)} of "
            f"{format_ns(self.limit_ns)} (slack {format_ns(self.slack_ns)})"
        )
        if self.unbudgeted:
            text += "; unbudgeted segments: " + ", ".join(f"{s.from_step} -> {s.to_step}" for s in self.unbudgeted)
        return text


def _latency_max(req: Requirement) -> Span | None:
    span = latency_span(req.constraint)
    return span if span is not None and span.max_ns is not None else None


def budget_paths(model: Model) -> tuple[BudgetPath, ...]:
    """Every requirement's budget path, in file order (pure; the model must be
    acyclic, which :mod:`aebcheck.model.semantics` checks first)."""
    out = []
    for req in model.requirements:
        limit = _latency_max(req)
        if limit is None:
            continue
        kids = [
            b
            for b in model.requirements
            if b.level == "budget" and req.id in b.derives_from and _latency_max(b) is not None
        ]
        if kids:
            path = _walk(model, req, limit, kids)
            if path is not None:
                out.append(path)
    return tuple(out)


def _walk(model: Model, req: Requirement, limit: Span, kids: list[Requirement]) -> BudgetPath | None:
    a, b = model.realization(limit.from_step), model.realization(limit.to_step)
    start, end = model.index.steps.get(a), model.index.steps.get(b)
    if start is None or end is None or start.chain != end.chain:
        return None
    chain = model.chain(start.chain)
    dependents: dict[str, list[str]] = {s.id: [] for s in chain.steps}
    for s in chain.steps:
        for d in s.depends_on:
            dependents.setdefault(d, []).append(s.id)

    def reaches(x: str, target: str) -> bool:
        return target in reachable(dependents, x)

    starting: dict[str, tuple[Requirement, str, int]] = {}  # from step -> (budget, its to step, max)
    for k in kids:
        c = _latency_max(k)
        assert c is not None and c.max_ns is not None  # kids have one
        to = model.realization(c.to_step)
        if reaches(to, b):
            starting.setdefault(model.realization(c.from_step), (k, to, c.max_ns))
    segments: list[Segment] = []
    cur = a
    for _ in range(len(chain.steps) + 1):
        if cur == b:
            return BudgetPath(
                requirement=req.id, from_step=a, to_step=b, limit_ns=limit.max_ns or 0, segments=tuple(segments)
            )
        if cur in starting:
            k, to, max_ns = starting[cur]
            segments.append(Segment(cur, to, k.id, max_ns))
            cur = to
            continue
        nxt = _nearest(cur, dependents, lambda x: x == b or (x in starting and reaches(x, b)))
        if nxt is None:
            return None  # b does not depend on a: no path to budget
        segments.append(Segment(cur, nxt))
        cur = nxt
    return None


def _nearest(start: str, dependents: dict[str, list[str]], good: Callable[[str], bool]) -> str | None:
    """Breadth-first along the dependents of ``start`` (excluding it)."""
    seen, todo = {start}, deque(dependents.get(start, ()))
    while todo:
        x = todo.popleft()
        if x in seen:
            continue
        seen.add(x)
        if good(x):
            return x
        todo.extend(dependents.get(x, ()))
    return None
