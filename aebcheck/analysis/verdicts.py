"""Verdicts: per constrained requirement (statistics against its acceptance) and
rolled up the traceability tree (per paragraph, LREQ and TREQ).

A requirement's verdict is ``pass``, ``fail`` or ``inconclusive``
(:func:`aebcheck.analysis.stats.verdict`). A node above the ECREQs *complies*
when every ECREQ beneath it (via ``derives_from``) passes, *does not comply*
when one fails, and is *not demonstrated* otherwise (an inconclusive ECREQ, or
none beneath it). Budgets are white-box diagnostics: they get their own
verdicts but take no part in the roll-up or the exit code.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from aebcheck.analysis.evaluate import Evaluation
from aebcheck.analysis.rootcause import derivation_depths
from aebcheck.analysis.stats import Verdict, clopper_pearson, runs_to_decide, verdict
from aebcheck.model.types import Acceptance

Compliance = Literal["complies", "does-not-comply", "not-demonstrated"]

#: budgets are white-box diagnostics: every other constrained level decides
DIAGNOSTIC_LEVEL = "budget"


def decides(level: str) -> bool:
    """Does a requirement of ``level`` decide compliance (and the exit code)?"""
    return level != DIAGNOSTIC_LEVEL


@dataclass(frozen=True)
class Decision:
    """The statistics and verdict of one constraint over ``runs`` runs.

    ``violations`` include the ``missing`` runs; ``interval`` is the two-sided
    Clopper-Pearson interval of the violation rate at ``confidence``;
    ``runs_to_decide`` is set for an inconclusive verdict only (None there when
    the observed rate cannot decide, see :func:`runs_to_decide`).
    """

    verdict: Verdict
    runs: int
    violations: int
    missing: int
    violation_rate: float
    interval: tuple[float, float]
    confidence: float
    max_violation_rate: float
    runs_to_decide: int | None


def decide(ev: Evaluation, acceptance: Acceptance) -> Decision:
    """Count the violations of ``ev`` and judge them against ``acceptance``."""
    n, k = ev.runs, ev.violations
    interval = clopper_pearson(k, n, acceptance.confidence)
    v = verdict(k, n, interval, acceptance.max_violation_rate)
    more = runs_to_decide(k, n, acceptance.confidence, acceptance.max_violation_rate) if v == "inconclusive" else None
    return Decision(
        v,
        n,
        k,
        ev.missing_count,
        k / n if n else 0.0,
        interval,
        acceptance.confidence,
        acceptance.max_violation_rate,
        more,
    )


def combine(verdicts: list[Verdict]) -> Compliance:
    """Roll several ECREQ verdicts up into one compliance statement."""
    if not verdicts:
        return "not-demonstrated"
    if "fail" in verdicts:
        return "does-not-comply"
    if all(v == "pass" for v in verdicts):
        return "complies"
    return "not-demonstrated"


def beneath(node: str, parents: Mapping[str, tuple[str, ...]], deciding: Mapping[str, Verdict]) -> tuple[str, ...]:
    """The deciding requirements (ECREQs) that derive from ``node``, transitively,
    in the order of ``deciding``."""
    below = derivation_depths(parents, node)
    return tuple(rid for rid in deciding if rid in below)


def roll_up(
    node: str, parents: Mapping[str, tuple[str, ...]], deciding: Mapping[str, Verdict]
) -> tuple[Compliance, tuple[str, ...]]:
    """``(compliance, ECREQ ids)`` of a paragraph or upper-level requirement."""
    ids = beneath(node, parents, deciding)
    return combine([deciding[i] for i in ids]), ids


def compliant(verdicts: list[Verdict], allow_inconclusive: bool = False) -> bool:
    """The exit-code question: does every deciding requirement pass?
    With ``allow_inconclusive`` an inconclusive verdict counts as a pass."""
    accepted = {"pass", "inconclusive"} if allow_inconclusive else {"pass"}
    return all(v in accepted for v in verdicts)
