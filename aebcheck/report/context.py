"""The dossier's content as plain data, built from the results and the typed model.

:func:`build_context` turns a :class:`~aebcheck.report.source.Source` (the typed
:class:`~aebcheck.analysis.results.Results` and the model built once from their
snapshot) into the format-neutral context that the HTML and the Markdown
templates share: the traceability tree and matrices, chain and architecture
diagrams, budgets, evidence figures, parameters and the reproduce command.
Nothing is recomputed here except presentation (ordering, anchors, figures);
every number comes from the results.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any

from aebcheck.analysis.results import RequirementResult, Results
from aebcheck.model import constraints
from aebcheck.model.types import Model, Requirement, Step
from aebcheck.report import diagrams, figures
from aebcheck.report.analytic import analytic_section, entries_by_id
from aebcheck.report.commands import reproduce
from aebcheck.report.evidence import _figure, budget_section, evidence_entry
from aebcheck.report.ids import anchor
from aebcheck.report.parameters import grouped
from aebcheck.report.render import interval, percent
from aebcheck.report.resources import resources_section
from aebcheck.report.source import Source

#: section id -> heading, in dossier order
SECTIONS = (
    ("summary", "Summary"),
    ("traceability", "Traceability"),
    ("chains", "Event chains"),
    ("budgets", "Budgets"),
    ("evidence", "Evidence per requirement"),
    ("analytic", "Analytic vs simulated"),
    ("resources", "Resources: cores, tasks and buses"),
    ("parameters", "Assumptions and parameters"),
    ("reproduce", "Reproduce"),
)
#: the section of a dossier judged on recorded traces (aebcheck check), after the summary
RECORDED = ("recorded", "Recorded traces")
COMPLIANCE_LABEL = {
    "complies": "complies",
    "does-not-comply": "does not comply",
    "not-demonstrated": "not demonstrated",
}
MARK = "\u25cf"  # a matrix cell that holds
VERDICT_LABEL = {"pass": "pass", "fail": "fail", "inconclusive": "inconclusive", "not-evaluable": "not evaluable"}


def _rollups(results: Results) -> dict[str, tuple[str, tuple[str, ...]]]:
    """Rolled-up compliance of paragraphs, LREQs and TREQs and the ECREQs that decide it, by id."""
    return {r.id: (r.verdict, r.requirements) for r in results.paragraphs + results.trace}


class _Tree:
    """The requirements of a model with their result entries, for the traceability tree."""

    def __init__(self, model: Model, results: Results):
        self.reqs = {r.id: r for r in model.requirements}
        self.entries = entries_by_id(results)
        self.rollups = _rollups(results)
        self.cases = {p.id: p.test_cases for p in results.paragraphs}
        self.children: dict[str, list[str]] = {}
        for r in model.requirements:
            for parent in r.derives_from:
                self.children.setdefault(parent, []).append(r.id)

    def node(self, rid: str) -> dict[str, Any]:
        spec, entry = self.reqs[rid], self.entries.get(rid)
        node: dict[str, Any] = {
            "kind": "requirement",
            "id": rid,
            "anchor": anchor("req", rid),
            "level": spec.level,
            "title": spec.title,
            "text": spec.text,
            "entry": entry,
            "formal": entry.constraint.formal if entry else "",
            "children": [],
        }
        if entry:
            node["status"], node["status_label"] = entry.verdict, VERDICT_LABEL.get(entry.verdict, entry.verdict)
        elif rid in self.rollups:
            c = self.rollups[rid][0]
            node["status"], node["status_label"] = c, COMPLIANCE_LABEL.get(c, c)
        else:
            node["status"], node["status_label"] = "none", "no verdict"
        node["children"] = [self.node(child) for child in self.children.get(rid, [])]
        return node


def traceability(model: Model, results: Results) -> list[dict[str, Any]]:
    """The tree paragraph -> LREQ -> TREQ -> ECREQ -> budgets, one root per paragraph.

    A requirement deriving from several parents appears under each of them.
    """
    tree = _Tree(model, results)
    roots = []
    for para in model.paragraphs:
        c, decided_by = tree.rollups.get(para.id, ("not-demonstrated", ()))
        roots.append(
            {
                "kind": "paragraph",
                "level": "",
                "entry": None,
                "formal": "",
                "id": para.id,
                "anchor": anchor("para", para.id),
                "regulation": para.regulation,
                "title": para.title,
                "text": para.text,
                "confirmed": para.confirmed,
                "status": c,
                "status_label": COMPLIANCE_LABEL.get(c, c),
                "decided_by": [{"id": r, "anchor": anchor("req", r)} for r in decided_by]
                + [{"id": c, "anchor": anchor("case", c)} for c in tree.cases.get(para.id, ())],
                "children": [tree.node(r) for r in tree.children.get(para.id, [])],
            }
        )
    return roots


def flatten(roots: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The tree as outline rows (``depth`` 0 = paragraph). ``target`` is set on the
    first row of a paragraph, LREQ or TREQ: the element that carries its anchor
    (ECREQs and budgets are anchored at their evidence and budget entries)."""
    rows, seen = [], set()

    def walk(node: dict[str, Any], depth: int) -> None:
        own = node["kind"] == "paragraph" or node["level"] in ("LREQ", "TREQ")
        rows.append({**node, "depth": depth, "target": own and node["anchor"] not in seen})
        seen.add(node["anchor"])
        for child in node["children"]:
            walk(child, depth + 1)

    for root in roots:
        walk(root, 0)
    return rows


def _constraint_steps(req: Requirement) -> tuple[str, ...]:
    """The steps the requirement's constraint names (its kind's step fields)."""
    c = req.constraint
    return constraints.kind_of(c).steps(c) if c is not None else ()


def matrices(model: Model) -> dict[str, Any]:
    """Requirements x steps (the steps a constraint names, resolved to the white-box
    step that realizes them) and requirements x functions (the functions those
    steps observe)."""
    realizes = {b: w for chain in model.chains for b, w in chain.realizes}
    observed = {
        s.id: s.observes.function for s in model.steps if s.observes is not None and s.observes.function is not None
    }
    wb_steps = [s.id for c in model.chains if c.view == "white-box" for s in c.steps]
    functions = [f.id for f in model.functions]
    rows = []
    for req in model.requirements:
        named = _constraint_steps(req)
        if not named:
            continue
        resolved = {realizes.get(s, s) for s in named}
        fns = {observed[s] for s in resolved if s in observed}
        rows.append(
            {
                "id": req.id,
                "anchor": anchor("req", req.id),
                "level": req.level,
                "cells_steps": [MARK if s in resolved else "" for s in wb_steps],
                "cells_functions": [MARK if f in fns else "" for f in functions],
                "named": list(named),
            }
        )
    return {
        "steps": [{"id": s, "anchor": anchor("step", s)} for s in wb_steps],
        "functions": [
            {"id": f.id, "anchor": anchor("function", f.id), "short": diagrams.short_function(f)}
            for f in model.functions
        ],
        "rows": rows,
    }


def _observed_at(step: Step) -> str:
    """Where a step is observed: ``function.event`` (`` (activation)``), ``scenario.event`` or ""."""
    obs = step.observes
    if obs is None:
        return ""
    if obs.function is None:
        return f"scenario.{obs.event}"
    return f"{obs.function}.{obs.event}" + (" (activation)" if obs.at == "activation" else "")


def chain_tables(model: Model) -> list[dict[str, Any]]:
    """Per chain its steps with description, dependencies and observation."""
    realized_by = {b: w for c in model.chains for b, w in c.realizes}
    out = []
    for chain in model.chains:
        steps = []
        for step in chain.steps:
            obs = step.observes
            steps.append(
                {
                    "id": step.id,
                    "anchor": anchor("step", step.id),
                    "description": step.description,
                    "depends_on": [{"id": d, "anchor": anchor("step", d)} for d in step.depends_on],
                    "observes": _observed_at(step),
                    "function": obs.function if obs is not None else None,
                    "realized_by": (
                        {"id": realized_by[step.id], "anchor": anchor("step", realized_by[step.id])}
                        if step.id in realized_by
                        else None
                    ),
                }
            )
        out.append(
            {
                "id": chain.id,
                "anchor": anchor("chain", chain.id),
                "title": chain.title,
                "view": chain.view,
                "refines": chain.refines,
                "steps": steps,
            }
        )
    return out


def function_table(model: Model) -> list[dict[str, Any]]:
    comps = {c.id: c for c in model.components}
    out = []
    for f in model.functions:
        as_written = diagrams.written(model, "functions", f.id)
        out.append(
            {
                "id": f.id,
                "anchor": anchor("function", f.id),
                "title": f.title,
                "component": f.component,
                "component_title": comps[f.component].title,
                "behavior": f.behavior,
                "activation": diagrams.describe_activation(f, as_written),
                "execution": diagrams.describe_time(as_written.get("execution", "0 ms")),
                "inputs": [{"id": i, "anchor": anchor("function", i)} for i in f.inputs],
            }
        )
    return out


def overall(paragraphs: list[dict[str, Any]], cases: Iterable[str] = ()) -> dict[str, str]:
    """The dossier's headline from the paragraphs' verdicts and the test cases' (a failing
    case does not comply, an inconclusive one is not demonstrated)."""
    states = [p["status"] for p in paragraphs]
    states += [{"pass": "complies", "fail": "does-not-comply"}.get(v, "not-demonstrated") for v in cases]
    if states and all(s == "complies" for s in states):
        status = "complies"
    elif "does-not-comply" in states:
        status = "does-not-comply"
    else:
        status = "not-demonstrated"
    return {"status": status, "label": COMPLIANCE_LABEL[status]}


#: the documents that define the semantics in force, relative to the docs folder
DOCS = (("Semantics of steps, behaviors and constraints", "semantics.md"), ("Model format", "model-format.md"))


def test_matrix(results: Results) -> dict[str, Any] | None:
    """The test matrix (cases x requirements): per case its scenario, the paragraphs it
    serves (linked) and its verdict; per cell the verdict with its interval, or None
    where the case is not judged by that requirement. None without test cases."""
    if not results.test_cases:
        return None
    columns: list[str] = []
    for c in results.test_cases:
        columns += [v.requirement for v in c.requirements if v.requirement not in columns]
    rows = []
    for c in results.test_cases:
        by_id = {v.requirement: v for v in c.requirements}
        cells = []
        for rid in columns:
            v = by_id.get(rid)
            cells.append(
                None
                if v is None
                else {
                    "verdict": v.verdict,
                    "label": VERDICT_LABEL.get(v.verdict, v.verdict),
                    "text": f"{v.violations}/{v.runs}, {interval(v.interval)} @{percent(v.confidence)}",
                    "title": v.formal,
                }
            )
        rows.append(
            {
                "id": c.id,
                "anchor": anchor("case", c.id),
                "title": c.title,
                "scenario": c.scenario,
                "paragraphs": [{"id": p, "anchor": anchor("para", p)} for p in c.paragraphs],
                "verdict": c.verdict,
                "label": VERDICT_LABEL.get(c.verdict, c.verdict),
                "cells": cells,
            }
        )
    return {"columns": [{"id": rid, "anchor": anchor("req", rid)} for rid in columns], "rows": rows}


def recorded_section(results: Results, model: Model) -> dict[str, Any] | None:
    """The recorded traces the verdicts rest on (None for a simulation): each with its
    SHA-256 and time span, the requirements they cannot measure and the measurement tables."""
    ev = results.evidence
    if ev is None:
        return None
    traces = [
        {
            "path": t.path,
            "format": t.format,
            "sha256": t.sha256,
            "span": f"{t.start_ns / 1e9:.9g} s to {t.end_ns / 1e9:.9g} s",
            "events": t.events,
            "instances": t.instances,
            "skipped": ", ".join(f"{k} {v}" for k, v in t.skipped.items()) or "none",
        }
        for t in ev.traces
    ]
    return {
        "traces": traces,
        "instances": results.runs,  # every instance (evidence.instances locates the first 10 000)
        "mapping": ev.mapping
        or ("the model's trace section" if "trace" in model.document else "aebcheck's own BTF names (replay --btf)"),
        "not_evaluable": [list(x) for x in ev.not_evaluable],
        # a value a table does not have (a triggered function's period) is a dash, not "None"
        "tables": [
            {**t, "rows": [["\u2013" if x is None else x for x in row] for row in t.get("rows", [])]} for t in ev.tables
        ],
    }


#: where a relative model path is relative to (docs/dossier.md, Summary)
RELATIVE_BASE = "relative to the directory the command ran in"
#: the cover's document metadata (model key ``document``), in cover order
DOCUMENT_FIELDS = (("id", "Document"), ("revision", "Revision"), ("author", "Author"), ("approver", "Approver"))


def document_metadata(model: Model) -> list[tuple[str, str]]:
    """``(label, value)`` of the model's ``document`` metadata that is given (the
    model's, or a ``--set document.revision=B``), in cover order; [] when none is."""
    given = model.document.get("document") or {}
    return [(label, str(given[key])) for key, label in DOCUMENT_FIELDS if given.get(key)]


def _rate_row(e: RequirementResult) -> dict[str, Any]:
    return {
        "id": e.id,
        "rate": e.violation_rate,
        "interval": e.interval,
        "max_rate": e.max_violation_rate,
        "verdict": e.verdict,
    }


def method_summary(results: Results) -> str:
    """How the verdicts were decided, for the summary ("" for the plain Monte Carlo alone)."""
    if not results.methods_stated():
        return ""
    by = results.deciding_methods()
    methods = " and ".join(m.replace("-", " ") for m in by)
    return (
        f"--method {results.method}"
        + (" --rare" if results.rare else "")
        + ": "
        + (f"{methods} where it decides (see each entry's 'Decided by'), " if by else "")
        + "the Monte Carlo elsewhere and as the cross-check (docs/statistics.md, Methods)"
    )


def build_context(
    source: Source, docs_base: str = "docs/", out_dir: str = "DIR", formats: Iterable[str] | None = None
) -> dict[str, Any]:
    """Everything the templates show, from ``source``; ``docs_base`` is the link
    prefix of the project's documentation folder, ``out_dir`` and ``formats``
    (None: the default ones) what the Reproduce command writes."""
    results, model = source.results, source.model
    evidence = [evidence_entry(e, source) for e in results.requirements]
    rate_rows = [_rate_row(e) for e in results.requirements + results.budgets]
    paragraphs = traceability(model, results)
    chosen = SECTIONS if results.evidence is None else (*SECTIONS[:1], RECORDED, *SECTIONS[1:])
    resources = resources_section(results)
    sections = [
        {"id": s, "anchor": anchor("sec", s), "title": t}
        for s, t in chosen
        if s != "resources" or resources is not None  # only for a model with resources
    ]
    return {
        "sections": sections,
        "section": {s["id"]: s for s in sections},
        "meta": {
            "name": results.model.name or model.name,
            "title": model.title,
            "description": model.description,
            "path": results.model.path,
            "path_base": "absolute"
            if os.path.isabs(results.model.path)
            else "relative to the directory the command ran in",
            "overrides": [f"{k}={v}" for k, v in results.model.overrides.items()],
            "document": document_metadata(model),
            "sha256": results.model.sha256,
            "tool": results.tool,
            "seed": results.seed,
            "runs": results.runs,
            "created": results.created,
            # which evidence decided the verdicts (``run --method``, ``--rare``); "" for the plain Monte Carlo
            "method": method_summary(results),
            # what a row of the statistics is: a simulated run, or a chain instance in a recording
            "rows": "runs" if results.evidence is None else "chain instances",
            "evidence": recorded_section(results, model),
        },
        "paragraphs": paragraphs,
        "trace_rows": flatten(paragraphs),
        "unconfirmed": [p for p in paragraphs if not p["confirmed"]],
        "overall": overall(paragraphs, [c.verdict for c in results.test_cases]),
        "test_matrix": test_matrix(results),
        "docs": [{"label": label, "title": f"docs/{name}", "href": docs_base + name} for label, name in DOCS],
        "matrix": matrices(model),
        "chain_figures": [_figure(f"chain-{f['id']}", f["title"], f["svg"]) for f in diagrams.chain_figures(model)],
        "chain_tables": chain_tables(model),
        "swimlanes": _figure("architecture", "Architecture: functions on components", diagrams.swimlanes(model)),
        "functions": function_table(model),
        "budgets": budget_section(source),
        "evidence": evidence,
        "rates": (
            _figure(
                "violation-rates",
                "Violation rate per requirement and budget",
                figures.rate_chart(rate_rows, "Violation rate per requirement and budget"),
            )
            if rate_rows
            else None
        ),
        "parameters": grouped(model),
        "analytic": analytic_section(results),
        "resources": resources,
        "reproduce": reproduce(results, out_dir, formats),
    }
