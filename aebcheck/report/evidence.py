"""Evidence per requirement and the budget section, from result entries.

An entry is a :class:`~aebcheck.analysis.results.RequirementResult` (an item of
``results.json``'s ``requirements`` or ``budgets``): statistics, verdict,
quantity, summary and histogram. The figure's limit and the axis term come from
the entry's constraint through its kind (limits in the quantity's unit); the
requirement's text and the budget paths from the typed model. Nothing is
recomputed here.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

from aebcheck.analysis.counterexample import Counterexample
from aebcheck.analysis.results import RequirementResult, Results
from aebcheck.model import constraints
from aebcheck.model.budgets import budget_paths as paths_of
from aebcheck.model.types import Model, Requirement, case_model
from aebcheck.model.units import format_ns
from aebcheck.report import figures
from aebcheck.report.commands import replay_command
from aebcheck.report.ids import anchor, figure_file
from aebcheck.report.source import Source
from aebcheck.report.timeline import chain_steps, counterexample_figure, time_origin, violation_steps

SUMMARY_KEYS = (
    ("min", "min"),
    ("p1", "1st percentile"),
    ("p50", "median"),
    ("p99", "99th percentile"),
    ("max", "max"),
    ("mean", "mean"),
)


def limits(entry: RequirementResult) -> tuple[float | None, float | None]:
    """``(lower, upper)`` allowed bounds of the measured quantity, in its unit, as
    the entry's constraint kind reads them (a detection's ``within`` is an upper bound)."""
    return constraints.kind(entry.constraint.kind).allowed(entry.constraint.to_dict())


def measured_term(entry: RequirementResult) -> str:
    """What the x axis shows, in the paper's notation: ``"latency t2 - t1"``."""
    return constraints.kind(entry.constraint.kind).term(entry.constraint.to_dict(), entry.quantity.name)


def _root_causes(rid: str, results: Results) -> list[dict[str, Any]]:
    return [{**asdict(rc), "anchor": anchor("req", rc.budget)} for rc in results.root_causes if rc.requirement == rid]


def _figure(name: str, title: str, svg: str) -> dict[str, str]:
    """A figure: its SVG, the file it is written to beside dossier.md (``name`` made
    safe: it comes from ids), its anchor."""
    return {"file": figure_file(name), "title": title, "svg": svg, "anchor": anchor("fig", name)}


def histogram_figure(entry: RequirementResult) -> dict[str, str] | None:
    """The entry's histogram with its limit, or None when nothing was measured."""
    hist = entry.histogram
    if not hist.counts:
        return None
    lower, upper = limits(entry)
    term = measured_term(entry)
    title = f"{entry.id}: {term} over {entry.runs} runs"
    svg = figures.histogram(
        hist.edges,
        hist.counts,
        quantity=term,
        unit=entry.quantity.unit,
        title=title,
        lower=lower,
        upper=upper,
        median=entry.summary.p50,
        runs=entry.runs,
        violations=entry.violations,
        missing=entry.missing,
    )
    return _figure(anchor("req", entry.id) + "-histogram", title, svg)


def _requirements(model: Model) -> dict[str, Requirement]:
    return {r.id: r for r in model.requirements}


def evidence_entry(entry: RequirementResult, source: Source) -> dict[str, Any]:
    """One requirement's evidence: histogram, summary rows, statistics, root causes."""
    results, reqs = source.results, _requirements(source.model)
    spec = reqs[entry.id]
    causes = _root_causes(entry.id, results) if entry.verdict != "pass" else []
    # the most explanatory budget (root causes come ordered) that goes with the violations
    top = next((c for c in causes if c["both"] and (c["lift"] or 0) > 1.0), None)
    if top is None:  # no budget explains: a plain statement, not a table of 0 % (unexplained)
        causes = []
    cause_fig = None
    shown = [c for c in causes if c["p_budget_given_violation"] is not None]
    if shown:
        title = f"{entry.id}: budgets violated together with it"
        cause_fig = _figure(
            anchor("req", entry.id) + "-root-causes",
            title,
            figures.bar_chart(
                [c["budget"] for c in shown],
                [c["p_budget_given_violation"] for c in shown],
                title=title,
                axis=f"P(budget violated | {entry.id} violated) [%]",
                reference=[c["p_budget_given_no_violation"] or 0.0 for c in shown],
                reference_label="given it is not violated",
            ),
        )
    check = next((x for x in results.crosscheck if x.requirement == entry.id), None)
    return {
        "unexplained": unexplained(entry, top is not None),
        "separations": [
            {**asdict(x), "significant": x.significant} for x in results.separations if x.requirement == entry.id
        ],
        "counterexample": counterexample_entry(entry.id, source),
        "id": entry.id,
        "anchor": anchor("req", entry.id),
        "entry": entry,
        "top_cause": {**top, "title": reqs[top["budget"]].title} if top else None,
        "check": check,
        "analytic_anchor": anchor("sec", "analytic"),
        "title": spec.title,
        "text": spec.text,
        "level": spec.level,
        "rationale": spec.rationale,
        "term": measured_term(entry),
        "unit": entry.quantity.unit,
        "summary": [
            {"label": label, "value": getattr(entry.summary, key)}
            for key, label in SUMMARY_KEYS
            if getattr(entry.summary, key) is not None
        ],
        "histogram": histogram_figure(entry),
        "root_causes": causes,
        "root_cause_figure": cause_fig,
        "parents": [{"id": p, "anchor": anchor("req" if p in reqs else "para", p)} for p in spec.derives_from],
    }


def unexplained(entry: RequirementResult, explained: bool) -> str | None:
    """For a requirement that does not pass, has violations and no budget whose
    violations go with them (lift > 1): the plain statement the dossier gives
    instead of a table of budgets; None otherwise."""
    if entry.verdict == "pass" or not entry.violations or explained:
        return None
    if entry.violations == entry.runs:
        return (
            f"No budget explains the violations of {entry.id}: every run violates it, so no budget's "
            "violations can go with its violations more than with the others. The cause is in the "
            "design itself (a limit no run meets), not in a budget that is sometimes exceeded."
        )
    return (
        f"No budget explains the violations of {entry.id}: no budget is violated more often in the "
        f"runs that violate {entry.id} than in the others (no lift above 1). The violations come from "
        "timing the budgets do not cover (an unbudgeted segment, the phases of the periodic functions, "
        "execution-time jitter between jobs); the counterexample below shows one such run."
    )


def counterexample_entry(rid: str, source: Source) -> dict[str, Any] | None:
    """The worst violating run of ``rid`` (the results' ``counterexamples``): its
    swim-lane figure and every step's instant after t0 (:func:`time_origin`)."""
    cx = next((c for c in source.results.counterexamples if c.requirement == rid), None)
    if cx is None:
        return None
    title = f"{rid}: run {cx.run}, its worst violation, job by job"
    return _counterexample_view(cx, source.model, source.results, anchor("req", rid) + "-counterexample", title)


def case_counterexamples(source: Source) -> list[dict[str, Any]]:
    """The counterexamples of the test cases (``test_cases[].counterexamples``), in case
    order: each as :func:`counterexample_entry` gives the model's, a run of the model on
    the case's scenario, with the ``replay --case`` command and the measured term."""
    results, model = source.results, source.model
    terms = {r.id: measured_term(r) for r in results.requirements}
    out = []
    for c in results.test_cases:
        case = next((t for t in model.test_cases if t.id == c.id), None)
        variant = model if case is None else case_model(model, case)
        for cx in c.counterexamples:
            title = f"Test case {c.id}, {cx.requirement}: run {cx.run}, its worst violation, job by job"
            name = anchor("case", c.id) + "-" + anchor("req", cx.requirement) + "-counterexample"
            view = _counterexample_view(cx, variant, results, name, title, c.id)
            out.append({**view, "case": c.id, "requirement": cx.requirement, "term": terms.get(cx.requirement, "")})
    return out


def _counterexample_view(
    cx: Counterexample, model: Model, results: Results, name: str, title: str, case: str | None = None
) -> dict[str, Any]:
    """A counterexample's figure (``name``: its file and anchor), its steps' instants
    after t0 and the command that replays it (of test case ``case`` if given)."""
    figure = _figure(name, title, counterexample_figure(cx, model, title))
    steps = dict(cx.steps)
    _, black = chain_steps(model.chains)
    start, stop = cx.window
    first_id, first = time_origin(steps, black, ("the window start", start))  # as in the figure
    order = {sid: k for k, sid in enumerate(black)}
    late = violation_steps(cx, model)  # drawn after the figure's axis break
    rows = [
        {
            "step": sid,
            "at": None if t < 0 else (t - first) / 1e6,
            "drawn": t >= 0 and start <= t <= stop,
            "late": sid in late,
        }
        for sid, t in sorted(steps.items(), key=lambda kv: (kv[1] < 0, kv[1], order.get(kv[0], len(order))))
    ]
    btf = f"run-{cx.run}.btf" if case is None else f"{case}-run-{cx.run}.btf"
    command = replay_command(results.model.path, cx.run, results.seed, results.model.overrides, btf=btf, case=case)
    return {
        "run": cx.run,
        "seed": results.seed,
        "value": cx.value,
        "unit": cx.unit,
        "figure": figure,
        "steps": rows,
        "first": first_id,
        "command": command,
    }


def budget_paths(model: Model) -> list[dict[str, Any]]:
    """The model layer's budget paths (:func:`aebcheck.model.budgets.budget_paths`:
    the budgets along a path summed against the end-to-end limit)."""
    out = []
    for p in paths_of(model):
        out.append(
            {
                "requirement": p.requirement,
                "anchor": anchor("req", p.requirement),
                "steps": list(p.steps),
                "limit": format_ns(p.limit_ns),
                "sum": format_ns(p.sum_ns),
                "slack": format_ns(p.slack_ns),
                "exceeded": p.exceeded,
                "segments": [
                    {
                        "from": s.from_step,
                        "to": s.to_step,
                        "budget": s.budget,
                        "anchor": anchor("req", s.budget) if s.budget else None,
                        "max": format_ns(s.max_ns) if s.max_ns is not None else None,
                    }
                    for s in p.segments
                ],
                "unbudgeted": [f"{s.from_step} \u2192 {s.to_step}" for s in p.unbudgeted],
            }
        )
    return out


def budget_section(source: Source) -> dict[str, Any]:
    """Per budget: limit, measured distribution, violation rate, verdict; plus the paths."""
    reqs = _requirements(source.model)
    rows = []
    for entry in source.results.budgets:
        spec = reqs[entry.id]
        lower, upper = limits(entry)
        rows.append(
            {
                "id": entry.id,
                "anchor": anchor("req", entry.id),
                "title": spec.title,
                "entry": entry,
                "lower": lower,
                "upper": upper,
                "unit": entry.quantity.unit,
                "summary": entry.summary,
                "parents": [{"id": p, "anchor": anchor("req", p)} for p in spec.derives_from],
                "histogram": histogram_figure(entry),
            }
        )
    return {"rows": rows, "paths": budget_paths(source.model)}
