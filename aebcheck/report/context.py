"""The dossier's content as plain data, built from ``results.json`` alone.

:func:`build_context` turns the results (the serialised
:class:`aebcheck.analysis.results.Results`, which carries the model snapshot
``model.document``) into the format-neutral context that the HTML and the
Markdown templates share: the traceability tree and matrices, chain and
architecture diagrams, budgets, evidence figures, parameters and the
reproduce command. Nothing is recomputed here except presentation
(ordering, anchors, figures); every number comes from the results.
"""

from __future__ import annotations

from typing import Any, Iterable, Mapping

from aebcheck.model import constraints
from aebcheck.report import diagrams, figures
from aebcheck.report.analytic import analytic_section, entries_by_id
from aebcheck.report.commands import reproduce
from aebcheck.report.evidence import _figure, budget_section, evidence_entry
from aebcheck.report.ids import anchor
from aebcheck.report.parameters import grouped

#: section id -> heading, in dossier order
SECTIONS = (
    ("summary", "Summary"), ("traceability", "Traceability"), ("chains", "Event chains"),
    ("budgets", "Budgets"), ("evidence", "Evidence per requirement"),
    ("analytic", "Analytic vs simulated"), ("parameters", "Assumptions and parameters"), ("reproduce", "Reproduce"),
)
COMPLIANCE_LABEL = {"complies": "complies", "does-not-comply": "does not comply",
                    "not-demonstrated": "not demonstrated"}
MARK = "\u25cf"  # a matrix cell that holds
VERDICT_LABEL = {"pass": "pass", "fail": "fail", "inconclusive": "inconclusive",
                 "not-evaluable": "not evaluable"}


def _rollups(data: Mapping[str, Any]) -> dict[str, Mapping[str, Any]]:
    """Rolled-up compliance of paragraphs, LREQs and TREQs, by id."""
    return {r["id"]: {"compliance": r["verdict"], "requirements": r.get("requirements", [])}
            for r in list(data.get("paragraphs", [])) + list(data.get("trace", []))}


def _requirement_node(rid: str, doc: Mapping[str, Any], entries, rollups, children) -> dict[str, Any]:
    spec = doc.get("requirements", {}).get(rid, {}) or {}
    entry = entries.get(rid)
    node = {"kind": "requirement", "id": rid, "anchor": anchor("req", rid), "level": spec.get("level", ""),
            "title": spec.get("title", ""), "text": spec.get("text", ""), "entry": entry,
            "formal": entry["constraint"]["formal"] if entry else "", "children": []}
    if entry:
        node["status"], node["status_label"] = entry["verdict"], VERDICT_LABEL.get(entry["verdict"], entry["verdict"])
    elif rid in rollups:
        c = rollups[rid]["compliance"]
        node["status"], node["status_label"] = c, COMPLIANCE_LABEL.get(c, c)
    else:
        node["status"], node["status_label"] = "none", "no verdict"
    for child in children.get(rid, []):
        node["children"].append(_requirement_node(child, doc, entries, rollups, children))
    return node


def traceability(doc: Mapping[str, Any], data: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The tree paragraph -> LREQ -> TREQ -> ECREQ -> budgets, one root per paragraph.

    A requirement deriving from several parents appears under each of them.
    """
    reqs = doc.get("requirements", {}) or {}
    children: dict[str, list[str]] = {}
    for rid, spec in reqs.items():
        for parent in (spec or {}).get("derives_from", []) or []:
            children.setdefault(str(parent), []).append(rid)
    entries, rollups = entries_by_id(data), _rollups(data)
    roots = []
    for reg_id, reg in (doc.get("regulations", {}) or {}).items():
        for pid, para in ((reg or {}).get("paragraphs", {}) or {}).items():
            c = rollups.get(pid, {}).get("compliance", "not-demonstrated")
            roots.append({"kind": "paragraph", "level": "", "entry": None, "formal": "", "id": pid, "anchor": anchor("para", pid), "regulation": reg_id,
                          "title": para.get("title", ""), "text": para.get("text", ""),
                          "confirmed": bool(para.get("confirmed", True)), "status": c,
                          "status_label": COMPLIANCE_LABEL.get(c, c),
                          "decided_by": [{"id": r, "anchor": anchor("req", r)}
                                         for r in rollups.get(pid, {}).get("requirements", [])],
                          "children": [_requirement_node(r, doc, entries, rollups, children)
                                       for r in children.get(pid, [])]})
    return roots


def flatten(roots: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The tree as outline rows (``depth`` 0 = paragraph). ``target`` is set on the
    first row of a paragraph, LREQ or TREQ: the element that carries its anchor
    (ECREQs and budgets are anchored at their evidence and budget entries)."""
    rows, seen = [], set()

    def walk(node: dict[str, Any], depth: int) -> None:
        own = node["kind"] == "paragraph" or node.get("level") in ("LREQ", "TREQ")
        rows.append({**node, "depth": depth, "target": own and node["anchor"] not in seen})
        seen.add(node["anchor"])
        for child in node["children"]:
            walk(child, depth + 1)

    for root in roots:
        walk(root, 0)
    return rows


def _constraint_steps(spec: Mapping[str, Any]) -> list[str]:
    """The steps the requirement's constraint names (its kind's step fields)."""
    c = (spec or {}).get("constraint") or {}
    return [str(c[k]) for k in constraints.kind(c["kind"]).step_fields if k in c] if c else []


def matrices(doc: Mapping[str, Any]) -> dict[str, Any]:
    """Requirements x steps (the steps a constraint names, resolved to the white-box
    step that realizes them) and requirements x functions (the functions those
    steps observe)."""
    chains = doc.get("chains", {}) or {}
    realizes: dict[str, str] = {}
    observed: dict[str, str] = {}
    for chain in chains.values():
        realizes.update({str(b): str(w) for b, w in (chain.get("realizes", {}) or {}).items()})
        for sid, step in (chain.get("steps", {}) or {}).items():
            fn = ((step or {}).get("observes") or {}).get("function")
            if fn:
                observed[sid] = fn
    wb_steps = [s for c in chains.values() if c.get("view") == "white-box" for s in (c.get("steps") or {})]
    functions = list((doc.get("functions", {}) or {}).keys())
    rows = []
    for rid, spec in (doc.get("requirements", {}) or {}).items():
        named = _constraint_steps(spec)
        if not named:
            continue
        resolved = {realizes.get(s, s) for s in named}
        fns = {observed[s] for s in resolved if s in observed}
        rows.append({"id": rid, "anchor": anchor("req", rid), "level": spec.get("level", ""),
                     "cells_steps": [MARK if s in resolved else "" for s in wb_steps],
                     "cells_functions": [MARK if f in fns else "" for f in functions],
                     "named": named})
    return {"steps": [{"id": s, "anchor": anchor("step", s)} for s in wb_steps],
            "functions": [{"id": f, "anchor": anchor("function", f),
                           "short": diagrams._short_function(doc, f)} for f in functions], "rows": rows}


def chain_tables(doc: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per chain its steps with description, dependencies and observation."""
    out = []
    realized_by = {str(b): str(w) for c in (doc.get("chains", {}) or {}).values()
                   for b, w in (c.get("realizes", {}) or {}).items()}
    for cid, chain in (doc.get("chains", {}) or {}).items():
        steps = []
        for sid, step in (chain.get("steps", {}) or {}).items():
            step = step or {}
            obs = step.get("observes") or {}
            where = (f"{obs['function']}.{obs.get('event', '')}" + (" (activation)" if obs.get("at") == "activation" else "")
                     if "function" in obs else (f"scenario.{obs['scenario']}" if "scenario" in obs else ""))
            steps.append({"id": sid, "anchor": anchor("step", sid), "description": step.get("description", ""),
                          "depends_on": [{"id": d, "anchor": anchor("step", d)} for d in step.get("depends_on", []) or []],
                          "observes": where, "function": obs.get("function"),
                          "realized_by": ({"id": realized_by[sid], "anchor": anchor("step", realized_by[sid])}
                                          if sid in realized_by else None)})
        out.append({"id": cid, "anchor": anchor("chain", cid), "title": chain.get("title", ""),
                    "view": chain.get("view", ""), "refines": chain.get("refines"), "steps": steps})
    return out


def function_table(doc: Mapping[str, Any]) -> list[dict[str, Any]]:
    comps = doc.get("components", {}) or {}
    return [{"id": fid, "anchor": anchor("function", fid), "title": f.get("title", fid),
             "component": f.get("component", ""), "component_title": (comps.get(f.get("component")) or {}).get("title", ""),
             "behavior": f.get("behavior", ""), "activation": diagrams.describe_activation(f.get("activation")),
             "execution": diagrams.describe_time(f.get("execution", "0 ms")),
             "inputs": [{"id": i, "anchor": anchor("function", i)} for i in f.get("inputs", []) or []]}
            for fid, f in (doc.get("functions", {}) or {}).items()]


def overall(paragraphs: list[dict[str, Any]]) -> dict[str, str]:
    """The dossier's headline from the paragraphs' verdicts."""
    states = [p["status"] for p in paragraphs]
    if states and all(s == "complies" for s in states):
        status = "complies"
    elif "does-not-comply" in states:
        status = "does-not-comply"
    else:
        status = "not-demonstrated"
    return {"status": status, "label": COMPLIANCE_LABEL[status]}


#: the documents that define the semantics in force, relative to the docs folder
DOCS = (("Semantics of steps, behaviors and constraints", "semantics.md"),
        ("Model format", "model-format.md"))


def build_context(data: Mapping[str, Any], docs_base: str = "docs/", out_dir: str = "DIR",
                  formats: Iterable[str] | None = None) -> dict[str, Any]:
    """Everything the templates show, from the results data; ``docs_base`` is
    the link prefix of the project's documentation folder, ``out_dir`` and
    ``formats`` (None: all) what the Reproduce command writes."""
    doc = data["model"].get("document", {}) or {}
    evidence = [evidence_entry(e, data) for e in data.get("requirements", [])]
    rate_rows = [{"id": e["id"], "rate": e["violation_rate"], "interval": e["interval"],
                  "max_rate": e["max_violation_rate"], "verdict": e["verdict"]}
                 for e in list(data.get("requirements", [])) + list(data.get("budgets", []))]
    paragraphs = traceability(doc, data)
    sections = [{"id": s, "anchor": anchor("sec", s), "title": t} for s, t in SECTIONS]
    return {
        "sections": sections, "section": {s["id"]: s for s in sections},
        "meta": {"name": data["model"].get("name") or doc.get("name", ""), "title": doc.get("title", ""),
                 "description": doc.get("description", ""), "path": data["model"].get("path", ""),
                 "sha256": data["model"].get("sha256", ""), "tool": data.get("tool", {}),
                 "seed": data["seed"], "runs": data["runs"], "created": data.get("created", "")},
        "paragraphs": paragraphs,
        "trace_rows": flatten(paragraphs),
        "unconfirmed": [p for p in paragraphs if not p["confirmed"]],
        "overall": overall(paragraphs),
        "docs": [{"label": label, "title": f"docs/{name}", "href": docs_base + name} for label, name in DOCS],
        "matrix": matrices(doc),
        "chain_figures": [_figure(f"chain-{f['id']}", f["title"], f["svg"]) for f in diagrams.chain_figures(doc)],
        "chain_tables": chain_tables(doc),
        "swimlanes": _figure("architecture", "Architecture: functions on components", diagrams.swimlanes(doc)),
        "functions": function_table(doc),
        "budgets": budget_section(data, doc),
        "evidence": evidence,
        "rates": (_figure("violation-rates", "Violation rate per requirement and budget",
                          figures.rate_chart(rate_rows, "Violation rate per requirement and budget"))
                  if rate_rows else None),
        "parameters": grouped(doc, data["model"].get("origins") or {}),
        "analytic": analytic_section(data),
        "reproduce": reproduce(data, out_dir, formats),
    }
