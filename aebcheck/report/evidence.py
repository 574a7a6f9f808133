"""Evidence per requirement and the budget section, from result entries.

An entry is one item of ``results.json``'s ``requirements`` or ``budgets``:
statistics, verdict, quantity, summary and histogram. The figure's limit
and the axis term come from the entry's constraint (limits in the quantity's
unit); nothing is recomputed here.
"""

from __future__ import annotations

from typing import Any, Mapping

from aebcheck.model import constraints
from aebcheck.model.units import format_ns
from aebcheck.report import figures
from aebcheck.report.commands import replay_command
from aebcheck.report.ids import anchor, figure_file
from aebcheck.report.timeline import chain_steps, counterexample_figure, time_origin

SUMMARY_KEYS = (("min", "min"), ("p1", "1st percentile"), ("p50", "median"), ("p99", "99th percentile"),
                ("max", "max"), ("mean", "mean"))


def limits(entry: Mapping[str, Any]) -> tuple[float | None, float | None]:
    """``(lower, upper)`` allowed bounds of the measured quantity, in its unit, as
    the entry's constraint kind reads them (a detection's ``within`` is an upper bound)."""
    c = entry["constraint"]
    return constraints.kind(c["kind"]).allowed(c)


def measured_term(entry: Mapping[str, Any]) -> str:
    """What the x axis shows, in the paper's notation: ``"latency t2 - t1"``."""
    c = entry["constraint"]
    return constraints.kind(c["kind"]).term(c, entry["quantity"]["name"])


def _root_causes(rid: str, data: Mapping[str, Any]) -> list[dict[str, Any]]:
    rows = [dict(rc) for rc in data.get("root_causes", []) or [] if rc.get("requirement") == rid]
    for r in rows:
        r["anchor"] = anchor("req", r["budget"])
    return rows


def _figure(name: str, title: str, svg: str) -> dict[str, str]:
    """A figure: its SVG, the file it is written to beside dossier.md (``name`` made
    safe: it comes from ids), its anchor."""
    return {"file": figure_file(name), "title": title, "svg": svg, "anchor": anchor("fig", name)}


def histogram_figure(entry: Mapping[str, Any]) -> dict[str, str] | None:
    """The entry's histogram with its limit, or None when nothing was measured."""
    hist = entry.get("histogram") or {}
    if not hist.get("counts"):
        return None
    lower, upper = limits(entry)
    term = measured_term(entry)
    title = f"{entry['id']}: {term} over {entry['runs']} runs"
    svg = figures.histogram(hist["edges"], hist["counts"], quantity=term, unit=entry["quantity"]["unit"],
                            title=title, lower=lower, upper=upper, median=(entry.get("summary") or {}).get("p50"),
                            runs=entry["runs"], violations=entry["violations"], missing=entry.get("missing", 0))
    return _figure(anchor("req", entry["id"]) + "-histogram", title, svg)


def evidence_entry(entry: Mapping[str, Any], data: Mapping[str, Any]) -> dict[str, Any]:
    """One requirement's evidence: histogram, summary rows, statistics, root causes."""
    doc = data["model"].get("document", {}) or {}
    spec = (doc.get("requirements", {}) or {}).get(entry["id"], {}) or {}
    summary = entry.get("summary") or {}
    unit = entry["quantity"]["unit"]
    causes = _root_causes(entry["id"], data) if entry["verdict"] != "pass" else []
    cause_fig = None
    shown = [c for c in causes if c.get("p_budget_given_violation") is not None]
    if shown:
        title = f"{entry['id']}: budgets violated together with it"
        cause_fig = _figure(anchor("req", entry["id"]) + "-root-causes", title, figures.bar_chart(
            [c["budget"] for c in shown], [c["p_budget_given_violation"] for c in shown], title=title,
            axis=f"P(budget violated | {entry['id']} violated) [%]",
            reference=[c.get("p_budget_given_no_violation") or 0.0 for c in shown],
            reference_label="given it is not violated"))
    # the most explanatory budget (root causes come ordered) that goes with the violations
    top = next((c for c in causes if c.get("both") and (c.get("lift") or 0) > 1.0), None)
    check = next((x for x in data.get("crosscheck", []) or [] if x["requirement"] == entry["id"]), None)
    return {
        "counterexample": counterexample_entry(entry["id"], data, doc),
        "id": entry["id"], "anchor": anchor("req", entry["id"]), "entry": entry,
        "top_cause": ({**top, "title": ((doc.get("requirements") or {}).get(top["budget"]) or {}).get("title", "")}
                      if top else None),
        "check": check, "analytic_anchor": anchor("sec", "analytic"),
        "title": spec.get("title", entry.get("title", "")), "text": spec.get("text", ""),
        "level": spec.get("level", entry.get("level", "")), "rationale": spec.get("rationale", ""),
        "term": measured_term(entry), "unit": unit,
        "summary": [{"label": label, "value": summary.get(key)} for key, label in SUMMARY_KEYS
                    if summary.get(key) is not None],
        "histogram": histogram_figure(entry), "root_causes": causes, "root_cause_figure": cause_fig,
        "parents": [{"id": p, "anchor": anchor("para" if p not in (doc.get("requirements") or {}) else "req", p)}
                    for p in spec.get("derives_from", []) or []],
    }


def counterexample_entry(rid: str, data: Mapping[str, Any], doc: Mapping[str, Any]) -> dict[str, Any] | None:
    """The worst violating run of ``rid`` (``results.json``'s ``counterexamples``): its
    swim-lane figure and every step's instant after t0 (:func:`time_origin`)."""
    cx = next((c for c in data.get("counterexamples", []) or [] if c["requirement"] == rid), None)
    if cx is None:
        return None
    title = f"{rid}: run {cx['run']}, its worst violation, job by job"
    figure = _figure(anchor("req", rid) + "-counterexample", title, counterexample_figure(cx, doc, title))
    steps = {k: int(v) for k, v in cx["steps"].items()}
    _, black = chain_steps(doc)
    start, stop = (int(x) for x in cx["window"])
    first_id, first = time_origin(steps, black, ("the window start", start))  # as in the figure
    order = {sid: k for k, sid in enumerate(black)}
    rows = [{"step": sid, "at": None if t < 0 else (t - first) / 1e6, "drawn": t >= 0 and start <= t <= stop}
            for sid, t in sorted(steps.items(), key=lambda kv: (kv[1] < 0, kv[1], order.get(kv[0], len(order))))]
    model = data.get("model", {})
    command = replay_command(str(model.get("path") or ""), cx["run"], data["seed"], model.get("overrides") or {},
                             btf=f"run-{cx['run']}.btf")
    return {"run": cx["run"], "seed": data["seed"], "value": cx.get("value"), "unit": cx["unit"],
            "figure": figure, "steps": rows, "first": first_id,
            "command": command}


def budget_paths(doc: Mapping[str, Any]) -> list[dict[str, Any]] | None:
    """The model layer's budget paths (:func:`aebcheck.model.budgets.budget_paths`:
    the budgets along a path summed against the end-to-end limit), rebuilt from
    the snapshot; None when they cannot be obtained (the dossier then says so)."""
    from aebcheck.model.budgets import budget_paths as paths
    from aebcheck.model.build import BuildError, build_model

    try:
        model = build_model(dict(doc))
    except (BuildError, KeyError, TypeError, ValueError):
        return None
    out = []
    for p in paths(model):
        out.append({"requirement": p.requirement, "anchor": anchor("req", p.requirement),
                    "steps": list(p.steps), "limit": format_ns(p.limit_ns), "sum": format_ns(p.sum_ns),
                    "slack": format_ns(p.slack_ns), "exceeded": p.exceeded,
                    "segments": [{"from": s.from_step, "to": s.to_step, "budget": s.budget,
                                  "anchor": anchor("req", s.budget) if s.budget else None,
                                  "max": format_ns(s.max_ns) if s.max_ns is not None else None}
                                 for s in p.segments],
                    "unbudgeted": [f"{s.from_step} \u2192 {s.to_step}" for s in p.unbudgeted]})
    return out


def budget_section(data: Mapping[str, Any], doc: Mapping[str, Any]) -> dict[str, Any]:
    """Per budget: limit, measured distribution, violation rate, verdict; plus the paths."""
    rows = []
    for entry in data.get("budgets", []) or []:
        spec = (doc.get("requirements", {}) or {}).get(entry["id"], {}) or {}
        lower, upper = limits(entry)
        rows.append({"id": entry["id"], "anchor": anchor("req", entry["id"]), "title": spec.get("title", ""),
                     "entry": entry, "lower": lower, "upper": upper, "unit": entry["quantity"]["unit"],
                     "summary": entry.get("summary") or {},
                     "parents": [{"id": p, "anchor": anchor("req", p)} for p in spec.get("derives_from", []) or []],
                     "histogram": histogram_figure(entry)})
    return {"rows": rows, "paths": budget_paths(doc)}
