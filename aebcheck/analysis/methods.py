"""Which evidence decides a requirement's verdict (``run --method``, docs/statistics.md, "Methods").

* ``mc``: the Monte Carlo's Clopper-Pearson verdict decides every requirement, as
  before this option existed; results.json has no ``decision``.
* ``exact``: where the analytic evaluation gives an exact violation probability
  ``P`` with a quadrature error bound ``e``, the verdict is read from the interval
  ``[P - e, P + e]``; elsewhere the Monte Carlo decides.
* ``auto`` (the default): the exact value decides where the Monte Carlo cannot (its
  verdict inconclusive, the rare-event case) and the two agree (the cross-check,
  :func:`aebcheck.analysis.assemble.crosscheck`; a disagreement means an assumption of
  the integration does not hold). A conclusive Monte Carlo verdict is kept, so that a
  model run before the option existed keeps its results.json byte for byte; where the
  exact value would give another verdict (a zero tolerance the runs did not happen to
  violate, or an exact value between the 95 % and the 99.9 % bound), the terminal says
  so (:func:`overruled`) and ``exact`` decides by it.

Importance sampling (``run --rare``) decides, when trustworthy, the requirements that
no exact value decides (:mod:`aebcheck.analysis.rare`). The Monte Carlo always runs at
the requested number of runs: its statistics stay in the entry as the cross-check.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from aebcheck.analysis.stats import Verdict

Method = Literal["auto", "exact", "mc"]
METHODS: tuple[Method, ...] = ("auto", "exact", "mc")
#: exact-first verdicts, and an unchanged model run as before gives the same
#: results.json (docs/statistics.md, "Methods")
DEFAULT_METHOD: Method = "auto"
#: ``MethodDecision.method`` of the two methods beside the Monte Carlo
EXACT, IMPORTANCE = "exact", "importance-sampling"


@dataclass(frozen=True)
class MethodDecision:
    """The evidence that decided a requirement when it is not the plain Monte Carlo.

    ``estimate`` and ``interval`` are the violation probability and the interval the
    verdict was read from (pass when ``upper <= max_violation_rate``, fail when
    ``lower > max_violation_rate``); ``monte_carlo`` is the verdict the plain Monte
    Carlo of the same entry alone would give (its statistics are the entry's own).

    Exact: ``error_bound`` the quadrature error bound, ``interval`` = estimate +- it
    (a deterministic bound, no confidence). Importance sampling: ``confidence``,
    ``runs`` (weighted runs), ``hits`` (violating ones), ``ess`` (their effective
    sample size), ``bias`` (the biased distributions, by parameter), ``note``."""

    method: str
    estimate: float
    interval: tuple[float, float]
    monte_carlo: Verdict
    error_bound: float | None = None
    confidence: float | None = None
    runs: int | None = None
    hits: int | None = None
    ess: float | None = None
    bias: Mapping[str, float] = field(default_factory=dict)
    note: str = ""


def interval_verdict(interval: tuple[float, float], max_violation_rate: float) -> Verdict:
    """``pass`` when the interval lies at or below the accepted rate, ``fail`` when it
    lies wholly above, ``inconclusive`` otherwise. Zero tolerance (rate 0), as the
    Monte Carlo's rule reads it (:func:`stats.verdict`): fail when the interval excludes
    0, else pass (the probability is 0 within the interval)."""
    lower, upper = interval
    if max_violation_rate <= 0.0:
        return "fail" if lower > 0.0 else "pass"
    if upper <= max_violation_rate:
        return "pass"
    if lower > max_violation_rate:
        return "fail"
    return "inconclusive"


def exact_decision(value: float, error_bound: float, monte_carlo: Verdict) -> MethodDecision:
    """The decision of an exact probability ``value`` +- ``error_bound`` (clipped to [0, 1])."""
    interval = (max(0.0, value - error_bound), min(1.0, value + error_bound))
    return MethodDecision(EXACT, value, interval, monte_carlo, error_bound=error_bound)


def verdict_of(decision: MethodDecision, max_violation_rate: float) -> Verdict:
    """The verdict ``decision`` gives against ``max_violation_rate``."""
    return interval_verdict(decision.interval, max_violation_rate)


def exact_decides(method: Method, agrees: bool, exact: Verdict, monte_carlo: Verdict) -> bool:
    """Does ``method`` let an exact probability whose verdict is ``exact`` decide a
    requirement whose Monte Carlo says ``monte_carlo``, given their cross-check
    (``agrees``)? Never when the exact value is inconclusive (the limit within its
    error bound): the other methods decide then. ``auto`` only where the Monte Carlo
    is inconclusive."""
    if exact == "inconclusive":
        return False
    if method == "exact":
        return True
    return method == "auto" and agrees and monte_carlo == "inconclusive"


def overruled(verdict: Verdict, exact: float, error_bound: float, max_violation_rate: float) -> Verdict | None:
    """The verdict an exact probability ``exact`` +- ``error_bound`` would give where it
    differs from the Monte Carlo's conclusive ``verdict`` that ``auto`` kept; None where
    they agree (or either is inconclusive)."""
    lo, hi = max(0.0, exact - error_bound), min(1.0, exact + error_bound)
    other = interval_verdict((lo, hi), max_violation_rate)
    return other if "inconclusive" not in (verdict, other) and other != verdict else None


__all__ = [
    "DEFAULT_METHOD",
    "EXACT",
    "IMPORTANCE",
    "METHODS",
    "Method",
    "MethodDecision",
    "exact_decides",
    "exact_decision",
    "interval_verdict",
    "overruled",
    "verdict_of",
]
