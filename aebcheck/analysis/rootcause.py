"""Root cause: which budget violations go with a requirement's violations.

For a requirement R and a budget B over the same runs:

* ``both``: runs where B and R are violated;
* ``p_budget_given_violation`` = P(B violated | R violated): the share of R's
  violations that come with a violation of B ("how much of R B explains");
* ``p_budget_given_no_violation`` = P(B violated | R not violated);
* ``lift`` = P(B | R) / P(B) = P(B and R) / (P(B) P(R)): > 1 when they go together.

Co-occurrence is not causation; the budget tree (``derives_from``) is what makes
a co-occurring budget a candidate cause, so each finding says whether B derives
(transitively) from R. Ordering and semantics: ``docs/statistics.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RootCause:
    """How budget ``budget`` co-occurs with the violations of ``requirement``.

    Rates are None when their condition never happened (no violation of R, no
    run without one, or B never violated for the lift).
    """

    requirement: str
    budget: str
    both: int
    requirement_violations: int
    budget_violations: int
    p_budget_given_violation: float | None
    p_budget_given_no_violation: float | None
    lift: float | None
    derived: bool  # True when the budget derives from the requirement (transitively)
    depth: int | None  # derivation steps from the requirement to the budget


def _ratio(num: int, den: int) -> float | None:
    return None if den == 0 else num / den


def co_violation(
    requirement: str, r_violated: np.ndarray, budget: str, b_violated: np.ndarray, depth: int | None = None
) -> RootCause:
    """The co-violation statistics of one requirement/budget pair (same run order)."""
    n = int(r_violated.shape[0])
    n_r, n_b = int(np.count_nonzero(r_violated)), int(np.count_nonzero(b_violated))
    both = int(np.count_nonzero(r_violated & b_violated))
    given = _ratio(both, n_r)
    given_not = _ratio(n_b - both, n - n_r)
    p_b = _ratio(n_b, n)
    lift = None if given is None or not p_b else given / p_b
    return RootCause(requirement, budget, both, n_r, n_b, given, given_not, lift, depth is not None, depth)


def _sort_key(rc: RootCause, order: int) -> tuple[bool, float, float, int, int]:
    """Positively associated budgets first (lift > 1), then by the share of R's
    violations they accompany, then by lift, closeness in the budget tree,
    and file order."""
    associated = rc.lift is not None and rc.lift > 1.0
    return (
        not associated,
        -(rc.p_budget_given_violation or 0.0),
        -(rc.lift or 0.0),
        rc.depth if rc.depth is not None else 1 << 30,
        order,
    )


def derivation_depths(parents: Mapping[str, tuple[str, ...]], root: str) -> dict[str, int]:
    """Shortest ``derives_from`` distance from each descendant to ``root``."""
    children: dict[str, list[str]] = {}
    for child, ps in parents.items():
        for p in ps:
            children.setdefault(p, []).append(child)
    depths, frontier = {}, [root]
    d = 0
    while frontier:
        d += 1
        nxt = []
        for node in frontier:
            for c in children.get(node, ()):
                if c not in depths and c != root:
                    depths[c] = d
                    nxt.append(c)
        frontier = nxt
    return depths


def root_causes(
    requirements: list[str],
    budgets: list[str],
    violated: Mapping[str, np.ndarray],
    parents: Mapping[str, tuple[str, ...]],
) -> list[RootCause]:
    """For each requirement (in the given order) every budget, most explanatory first.

    ``violated`` maps ids to per-run violation masks (missing counts as violated);
    ``parents`` maps requirement ids to their ``derives_from``.
    """
    out: list[RootCause] = []
    for rid in requirements:
        depths = derivation_depths(parents, rid)
        found = [
            (co_violation(rid, violated[rid], bid, violated[bid], depths.get(bid)), i) for i, bid in enumerate(budgets)
        ]
        out.extend(rc for rc, _ in sorted(found, key=lambda item: _sort_key(*item)))
    return out
