"""Bisection for a lever's compliance boundary, with adaptive Monte Carlo runs.

The search is independent of simulation: it sees an ordered tuple of candidate
lever values and an ``evaluate(index, runs) -> Point`` function. For goal
``min`` the lever is assumed monotone with *fail* at small values and *pass*
at large ones (e.g. the sensor's frequency); for goal ``max`` the other way
round (the candidates are then searched in reverse order, so one algorithm
serves both).

A Monte Carlo verdict has three values. Near the boundary it is
``inconclusive``; there the search asks for more runs (the analysis' estimate
of the runs that would decide at the observed rate, at least twice as many as
before) until ``max_runs``. When a point stays inconclusive, the search finds
both the first proven pass and the last proven fail, and the boundary is the
interval of lever values between them.

Monotonicity is checked on every evaluated point: in search order, verdict
ranks (fail < inconclusive < pass) must not decrease. A violation is reported;
the result is then only the best reading of the evidence.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Literal

from aebcheck.analysis.stats import Verdict

_RANK = {"fail": 0, "inconclusive": 1, "pass": 2}


@dataclass(frozen=True)
class Point:
    """The evidence at one candidate: its overall ``verdict`` (pass only when every
    requirement passes), the ``runs`` it rests on, ``runs_to_decide`` (runs that
    would decide an inconclusive verdict at the observed rate; None if unknown or
    decided) and ``detail`` (whatever the evaluator attaches, e.g. per-requirement
    evidence)."""

    index: int
    verdict: Verdict
    runs: int
    runs_to_decide: int | None = None
    detail: object = field(default=None, compare=False)


@dataclass(frozen=True)
class Boundary:
    """What the search established, as indices into the candidate values.

    ``found``: index of the extreme passing candidate (smallest for ``min``), or
    None when no candidate passes. ``neighbour``: the candidate next to it on the
    failing side (None at the end of the range). ``last_fail``: the nearest proven
    fail on the failing side (None if none). ``narrowed`` is True when the found
    value and the last fail are adjacent candidates (the boundary is known to the
    tolerance); otherwise the boundary lies between ``last_fail`` and ``found``.
    ``points``: every evaluation, in evaluation order (the latest per index counts).
    """

    goal: Literal["min", "max"]
    found: int | None
    neighbour: int | None
    last_fail: int | None
    narrowed: bool
    monotone: bool
    points: tuple[Point, ...]

    def latest(self) -> dict[int, Point]:
        """The latest (most runs) evaluation per candidate index."""
        out: dict[int, Point] = {}
        for p in self.points:
            out[p.index] = p
        return out


def next_runs(point: Point, max_runs: int) -> int | None:
    """How many runs to try next at an inconclusive point, or None at the cap:
    the runs that would decide at the observed rate, at least double, at most ``max_runs``."""
    if point.verdict != "inconclusive" or point.runs >= max_runs:
        return None
    want = max(2 * point.runs, point.runs_to_decide or 0)
    return min(want, max_runs)


def is_monotone(points: Sequence[Point], order: Sequence[int]) -> bool:
    """Verdict ranks never decrease along ``order`` (candidate indices in search order)."""
    latest: dict[int, Point] = {}
    for p in points:
        latest[p.index] = p
    position = {idx: k for k, idx in enumerate(order)}
    ranks = [_RANK[latest[i].verdict] for i in sorted(latest, key=position.__getitem__)]
    return all(a <= b for a, b in itertools.pairwise(ranks))


def find_boundary(
    count: int,
    evaluate: Callable[[int, int], Point],
    *,
    goal: Literal["min", "max"] = "min",
    runs: int,
    max_runs: int,
) -> Boundary:
    """Search ``count`` ordered candidates (index 0 = smallest value) for the
    extreme passing one. ``evaluate(index, runs)`` must return a :class:`Point`.

    Cost: about log2(count) evaluations per bisection, each repeated with more
    runs while inconclusive; a second bisection runs only when an inconclusive
    zone remains.
    """
    if count < 1:
        raise ValueError("no candidate values")
    if not 1 <= runs <= max_runs:
        raise ValueError(f"runs ({runs}) must be between 1 and max_runs ({max_runs})")
    order = list(range(count)) if goal == "min" else list(range(count - 1, -1, -1))
    points: list[Point] = []
    cache: dict[int, Point] = {}

    def judge(pos: int) -> str:
        """Verdict at search position ``pos``, adding runs while inconclusive."""
        idx = order[pos]
        if idx in cache:
            return cache[idx].verdict
        n: int | None = runs
        while n is not None:
            point = evaluate(idx, n)
            if point.index != idx:
                raise ValueError(f"evaluator returned index {point.index} for {idx}")
            points.append(point)
            n = next_runs(point, max_runs)
        cache[idx] = point
        return point.verdict

    last = len(order) - 1
    if judge(last) != "pass":  # nothing passes (under monotonicity)
        fail_pos = last if cache[order[last]].verdict == "fail" else None
        return _result(goal, order, None, fail_pos, points)
    if judge(0) == "pass":  # the whole range passes: the range end is the answer
        return _result(goal, order, 0, None, points)
    # first bisection: a = not proven pass, b = proven pass
    a, b = 0, last
    while b - a > 1:
        m = (a + b) // 2
        if judge(m) == "pass":
            b = m
        else:
            a = m
    # second bisection: last proven fail at or below a (f = proven fail, g = not proven fail)
    fails = [pos for pos in range(a + 1) if order[pos] in cache and cache[order[pos]].verdict == "fail"]
    f = _last_fail(judge, max(fails), a) if fails else None
    return _result(goal, order, b, f, points)


def _last_fail(judge: Callable[[int], str], f: int, g: int) -> int:
    """Largest search position in ``[f, g]`` with a proven fail, given that ``f`` is one."""
    if judge(g) == "fail":
        return g
    while g - f > 1:  # judge(f) == fail, judge(g) != fail
        m = (f + g) // 2
        if judge(m) == "fail":
            f = m
        else:
            g = m
    return f


def _result(goal, order, found_pos, fail_pos, points) -> Boundary:
    found = order[found_pos] if found_pos is not None else None
    neighbour = order[found_pos - 1] if found_pos not in (None, 0) else None
    last_fail = order[fail_pos] if fail_pos is not None else None
    if found_pos is None:
        narrowed = fail_pos == len(order) - 1
    elif found_pos == 0:
        narrowed = True  # the boundary lies at or beyond the end of the range
    else:
        narrowed = fail_pos is not None and found_pos - fail_pos == 1
    return Boundary(goal, found, neighbour, last_fail, narrowed, is_monotone(points, order), tuple(points))
