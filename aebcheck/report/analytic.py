"""The dossier's "Analytic vs simulated" section, from the results alone.

``Results.analytic`` is the analytic evaluation (:class:`AnalyticReport`,
docs/analytic.md) and ``Results.crosscheck`` its exact probabilities beside
the simulated rates (:func:`aebcheck.analysis.assemble.crosscheck`). This
module only arranges them: the exact-vs-Monte-Carlo table (a disagreement is
an error), the bounds table and the derived design quantities with their
equations. Latencies are shown in ms as the analysis gives them in ns.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict
from typing import Any

from aebcheck.analysis.analytic.derived import DerivedQuantity
from aebcheck.analysis.analytic.report import AnalyticReport, ConstraintAnalysis
from aebcheck.analysis.results import CrossCheck, RequirementResult, Results
from aebcheck.report.figures import fmt_value
from aebcheck.report.ids import anchor

#: classification of a bound against its constraint -> badge status
CLASS_STATUS = {"feasible": "pass", "infeasible": "fail"}


def ms(ns: int | None, supremum: bool = False) -> str:
    """``810_000_000 -> "810 ms"``; a supremum (approached, never reached) as ``"< 810 ms"``."""
    if ns is None:
        return "\u2013"
    return ("< " if supremum else "") + f"{fmt_value(ns / 1e6, 6)} ms"


def limit(c: ConstraintAnalysis) -> str:
    """The constraint's limits in the paper's notation, e.g. ``"\u2265 800 ms"``."""
    parts = []
    if c.min_ns is not None:
        parts.append(f"\u2265 {ms(c.min_ns)}")
    if c.max_ns is not None:
        parts.append(f"\u2264 {ms(c.max_ns)}")
    return " and ".join(parts) or "\u2013"


def quantity_value(q: DerivedQuantity) -> str:
    """A design quantity with its unit; times under a second in ms (500 ms, not 0.5 s)."""
    if q.unit == "s" and abs(q.value) < 1:
        return f"{fmt_value(q.value * 1e3, 6)} ms"
    return f"{fmt_value(q.value, 6)} {q.unit}"


def entries_by_id(results: Results) -> dict[str, RequirementResult]:
    """Result entries of every constrained requirement and budget, by id."""
    return {e.id: e for e in results.requirements + results.budgets}


#: bases whose [best, worst] every simulated latency must respect ("given a timely
#: detection" bounds only the runs whose warning is not late)
UNCONDITIONAL = ("timing", "timing, given detection", "sensor model")
_EPS_MS = 1e-6  # the summary's ms floats against integer-ns bounds


def _simulated_range(c: ConstraintAnalysis, entry: RequirementResult | None) -> tuple[str, str | None]:
    """The simulated ``[min, max]`` of a latency (ms) and whether it lies within the
    analytic [best, worst] (``"inside"``/``"outside"``; None where that is not required)."""
    if entry is None or entry.quantity.unit != "ms" or entry.summary.min is None or entry.summary.max is None:
        return "\u2013", None
    lo, hi = entry.summary.min, entry.summary.max
    shown = f"[{fmt_value(lo, 6)}, {fmt_value(hi, 6)}] ms"
    if c.basis not in UNCONDITIONAL or c.best_ns is None or c.worst_ns is None:
        return shown, None
    worst = c.worst_ns / 1e6
    above = hi >= worst - _EPS_MS if c.worst_is_supremum else hi > worst + _EPS_MS
    inside = lo >= c.best_ns / 1e6 - _EPS_MS and not above
    return shown, "inside" if inside else "outside"


def _probability_rows(
    an: AnalyticReport, entries: Mapping[str, RequirementResult], checks: Mapping[str, CrossCheck]
) -> list[dict[str, Any]]:
    rows = []
    for c in an.constraints:
        p, rid = c.probability, c.requirement
        if p is None:
            continue
        e, x = entries.get(rid), checks.get(rid)
        rows.append(
            {
                "id": rid,
                "anchor": anchor("req", rid),
                "level": c.level,
                "formal": e.constraint.formal if e else f"{c.from_step} \u2192 {c.to_step}",
                "exact": p.value,
                "error_bound": p.error_bound,
                "method": p.method,
                "error_shown": f"{p.error_bound:.0e}" if p.error_bound else "0",
                "max_rate": c.max_violation_rate,
                "meets": c.meets_acceptance,
                "entry": e,
                "check": x,
                "status": ("none" if x is None else "pass" if x.agrees else "error"),
                "status_label": ("not simulated" if x is None else "agrees" if x.agrees else "DISAGREES"),
            }
        )
    return rows


def _bound_rows(an: AnalyticReport, entries: Mapping[str, RequirementResult]) -> list[dict[str, Any]]:
    rows = []
    for c in an.constraints:
        cls = c.classification
        simulated, within = _simulated_range(c, entries.get(c.requirement))
        rows.append(
            {
                "id": c.requirement,
                "anchor": anchor("req", c.requirement),
                "level": c.level,
                "steps": f"{c.from_step} \u2192 {c.to_step}",
                "limit": limit(c),
                "basis": c.basis,
                "best": ms(c.best_ns),
                "worst": ms(c.worst_ns, c.worst_is_supremum),
                "davare": ms(c.davare_ns),
                "duerr": ms(c.duerr_ns),
                "published": (
                    "\u2013" if c.davare_ns is None and c.duerr_ns is None else f"{ms(c.davare_ns)} / {ms(c.duerr_ns)}"
                ),
                "simulated": simulated,
                "within": within,
                "classification": cls,
                "class_status": CLASS_STATUS.get(cls, "inconclusive" if c.best_ns is not None else "none"),
                "note": c.note,
            }
        )
    return rows


def analytic_section(results: Results) -> dict[str, Any]:
    """Everything the section shows; ``available`` False (with ``why``) for results
    that carry no analytic evaluation."""
    an = results.analytic
    if an is None:
        return {
            "available": False,
            "why": "these results carry no analytic evaluation (written by an older "
            "aebcheck, or the evaluation failed: see the warning of that run); run 'aebcheck analyze MODEL'.",
        }
    entries = entries_by_id(results)
    checks = {x.requirement: x for x in results.crosscheck}
    prob_rows = _probability_rows(an, entries, checks)
    conditions: list[str] = []
    for c in an.constraints:
        for cond in c.probability.conditions if c.probability is not None else ():
            if cond not in conditions:
                conditions.append(cond)
    no_exact = [
        {"id": c.requirement, "anchor": anchor("req", c.requirement), "note": c.note}
        for c in an.constraints
        if c.probability is None and c.requirement in entries
    ]
    confidence = next(iter(checks.values())).confidence if checks else None
    bad = [r for r in prob_rows if r["status"] == "error"]
    bounds = _bound_rows(an, entries)
    outside = [b for b in bounds if b["within"] == "outside"]
    if not checks:
        headline = {"status": "none", "label": "no exact probability to compare"}
    elif bad or outside:
        headline = {
            "status": "error",
            "label": f"{len(bad)} of {len(checks)} exact probabilities and {len(outside)} simulated ranges DISAGREE",
        }
    else:
        headline = {"status": "pass", "label": f"{len(checks)} of {len(checks)} exact probabilities agree"}
    return {
        "available": True,
        "headline": headline,
        "probabilities": prob_rows,
        "conditions": conditions,
        "exact_note": an.exact_note,
        "no_exact": no_exact,
        "confidence": confidence,
        "disagreements": bad,
        "bounds": bounds,
        "outside": outside,
        "quantities": [{**asdict(q), "shown": quantity_value(q)} for q in an.quantities],
        "overruled": [{"id": e.id, "entry": e, "check": c, "exact_verdict": v} for e, c, v in results.overruled()],
        "decided": bool(results.deciding_methods()),
    }
