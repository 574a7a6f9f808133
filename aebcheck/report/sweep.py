"""The sweep dossier (HTML and Markdown) from a ``sweep.json`` document alone.

Like the main dossier it needs no simulation: every number comes from the
document (``schemas/sweep.schema.json``). It holds the grid's verdict table and,
per requirement, a figure of the violation rate against the lever with the
interval band and the accepted maximum (:func:`lever_chart`). The templates
(``templates/sweep.*.j2``) use the main dossier's format macros
(``html/fmt.j2``, ``md/fmt.j2``), so both dossiers look alike.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from aebcheck.outdir import replace_directory
from aebcheck.report.figures import fmt_value, legend
from aebcheck.report.ids import anchor, figure_file
from aebcheck.report.render import environment
from aebcheck.report.svg import (
    ACCENT,
    BAD_FILL,
    GRID,
    INK,
    MUTED,
    OK_FILL,
    el,
    line,
    nice_ticks,
    polygon,
    svg,
    text_el,
    text_width,
    tick_label,
)
from aebcheck.report.write import owned_by

#: series colours (the first is the dossier's blue); marker fills show the verdict
SERIES = (OK_FILL, ACCENT, "#009e73", "#cc79a7", MUTED, "#56b4e9")
VERDICT_FILL = {"pass": OK_FILL, "fail": BAD_FILL, "inconclusive": "#9aa5b1"}
#: the sweep dossier's sections, as the main dossier's (anchor, title)
SECTIONS = tuple(
    {"id": sid, "anchor": anchor("sec", sid), "title": title}
    for sid, title in (
        ("sweep", "Sweep"),
        ("verdicts", "Verdicts per configuration"),
        ("budgets", "Budgets per configuration (diagnostics)"),
        ("figures", "Violation rate against the lever"),
    )
)
#: the section of a sweep over a model with a test matrix, after the verdicts
MATRIX_SECTION = {"id": "matrix", "anchor": anchor("sec", "matrix"), "title": "Test cases per configuration"}


def lever_chart(
    series: Sequence[Mapping[str, Any]],
    *,
    title: str,
    axis: str,
    max_rate: float,
    categories: Sequence[str] | None = None,
) -> str:
    """Violation rate (fractions, shown in %) against a lever.

    ``series``: dicts with ``label`` and ``points``: dicts with ``x`` (lever
    value in ``axis`` units, or the category position 0, 1, ...), ``rate``,
    ``interval`` (lo, hi) and ``verdict``. ``categories``: tick labels of a
    non-numeric lever.
    """
    points = [p for s in series for p in s["points"]]
    if not points:
        raise ValueError("lever_chart needs at least one point")
    W, H, L, R, T, B = 760.0, 330.0, 70.0, 24.0, 44.0, 52.0
    pw, ph = W - L - R, H - T - B
    if categories is not None:
        x_lo, x_hi = -0.5, len(categories) - 0.5
        xt: list[float] = [float(k) for k in range(len(categories))]
    else:
        x_lo, x_hi = min(float(p["x"]) for p in points), max(float(p["x"]) for p in points)
        pad = (x_hi - x_lo) * 0.04 or max(abs(x_lo) * 0.1, 1.0)
        x_lo, x_hi = x_lo - pad, x_hi + pad
        xt = [v for v in nice_ticks(x_lo, x_hi, 7) if x_lo <= v <= x_hi]
    top = max(max(max(p["interval"][1], p["rate"]) for p in points), max_rate) * 100 * 1.1
    yt = nice_ticks(0.0, max(top, 1e-3), 5)
    if yt[-1] < top:  # nice_ticks stops at the last tick inside the range: the axis must cover it
        yt.append(round(yt[-1] + (yt[1] - yt[0]), 12))

    def xs(x: float) -> float:
        return L + (float(x) - x_lo) / (x_hi - x_lo) * pw

    def ys(rate: float) -> float:
        return T + ph - rate * 100 / yt[-1] * ph

    body = []
    for v in yt:
        body.append(line(L, ys(v / 100), L + pw, ys(v / 100), stroke=GRID, stroke_width="1"))
        body.append(text_el(L - 8, ys(v / 100) + 4, tick_label(v, yt), text_anchor="end", fill=INK, font_size="11"))
    for k, v in enumerate(xt):
        label = categories[k] if categories is not None else tick_label(v, xt)
        body.append(line(xs(v), T + ph, xs(v), T + ph + 5, stroke=INK, stroke_width="1"))
        body.append(text_el(xs(v), T + ph + 18, label, text_anchor="middle", fill=INK, font_size="11"))
    for k, s in enumerate(series):
        colour = SERIES[k % len(SERIES)]
        pts = sorted(s["points"], key=lambda p: float(p["x"]))
        if len(pts) > 1:
            band = [(xs(p["x"]), ys(p["interval"][1])) for p in pts] + [
                (xs(p["x"]), ys(p["interval"][0])) for p in reversed(pts)
            ]
            body.append(polygon(band, fill=colour, fill_opacity="0.18", stroke="none"))
            body.append(
                el(
                    "polyline",
                    points=" ".join(f"{xs(p['x']):.2f},{ys(p['rate']):.2f}" for p in pts),
                    fill="none",
                    stroke=colour,
                    stroke_width="1.8",
                )
            )
        for p in pts:
            x = xs(p["x"])
            body.append(line(x, ys(p["interval"][0]), x, ys(p["interval"][1]), stroke=colour, stroke_width="1.2"))
            body.append(
                el(
                    "circle",
                    cx=x,
                    cy=ys(p["rate"]),
                    r=4.0,
                    fill=VERDICT_FILL.get(p["verdict"], MUTED),
                    stroke=INK,
                    stroke_width="0.8",
                )
            )
    body.append(line(L, ys(max_rate), L + pw, ys(max_rate), stroke=INK, stroke_width="1.6", stroke_dasharray="5 3"))
    body.append(line(L, T, L, T + ph, stroke=INK, stroke_width="1.2"))
    body.append(line(L, T + ph, L + pw, T + ph, stroke=INK, stroke_width="1.2"))
    body.append(text_el(L + pw / 2, H - 10, axis, text_anchor="middle", fill=INK, font_size="12.5"))
    body.append(
        text_el(
            16,
            T + ph / 2,
            "violation rate [%]",
            text_anchor="middle",
            fill=INK,
            font_size="12.5",
            transform=f"rotate(-90 16 {T + ph / 2:.2f})",
        )
    )
    limit = f"accepted maximum {fmt_value(max_rate * 100)} %"
    body.append(legend([("limit", limit)], L, 18))
    cx = L + 20 + text_width(limit, 11.5) + 18
    for verdict in ("pass", "fail", "inconclusive"):
        body.append(el("circle", cx=cx + 5, cy=15.0, r=4.0, fill=VERDICT_FILL[verdict], stroke=INK, stroke_width="0.8"))
        body.append(text_el(cx + 14, 19, verdict, fill=INK, font_size="11.5"))
        cx += 14 + text_width(verdict, 11.5) + 14
    if len(series) > 1:
        cx = L
        for k, s in enumerate(series):
            body.append(line(cx, 31, cx + 16, 31, stroke=SERIES[k % len(SERIES)], stroke_width="2"))
            body.append(text_el(cx + 20, 35, s["label"], fill=INK, font_size="10.5"))
            cx += 20 + text_width(s["label"], 10.5) + 14
    return svg(
        W,
        H,
        title,
        "".join(body),
        "Violation rate against the lever with its confidence band and the accepted maximum.",
    )


def _x_lever(levers: Sequence[Mapping[str, Any]]) -> int:
    """The lever on the x axis: the first whose values are all numbers of one dimension."""
    for k, lever in enumerate(levers):
        dims = {v.get("dimension") for v in lever["values"]}
        if len(dims) == 1 and all("si" in v for v in lever["values"]):
            return k
    return 0


def _axis(lever: Mapping[str, Any]) -> tuple[str, dict[str, float]]:
    """The unit of a numeric lever's axis and each value's position on it: the unit
    the values were given in when they share one (``km/h`` for ``80 km/h,100 km/h``),
    else the SI unit of their dimension (``m/s`` for ``80 km/h,25 m/s``)."""
    from aebcheck.model.units import unit_of

    units = {unit_of(v["text"]) for v in lever["values"]}
    if len(units) == 1:
        ((unit, factor),) = units
        if unit:
            return unit, {v["text"]: float(Fraction(v["si"]) / factor) for v in lever["values"]}
    return lever["unit"], {v["text"]: v["si"] for v in lever["values"]}


def _points(configurations: Sequence[Mapping[str, Any]], rid: str) -> list[dict[str, Any]]:
    """Requirement ``rid``'s rate, interval and verdict at each configuration, at the
    position ``x`` that :func:`figures` gives the configuration on the lever's axis."""
    out = []
    for c in configurations:
        d = next(r for r in c["requirements"] if r["id"] == rid)
        out.append({"x": c["x"], "rate": d["violation_rate"], "interval": d["interval"], "verdict": d["verdict"]})
    return out


def figures(doc: Mapping[str, Any]) -> list[dict[str, Any]]:
    """One figure per requirement; one series per combination of the other levers (for a
    model with a test matrix, and a requirement that judges test cases, one more per case)."""
    levers = doc["levers"]
    k = _x_lever(levers)
    xl = levers[k]
    numeric = all("si" in v for v in xl["values"])
    if numeric:
        shown_unit, position = _axis(xl)
    else:
        shown_unit, position = "", {v["text"]: float(i) for i, v in enumerate(xl["values"])}
    others = [lv for i, lv in enumerate(levers) if i != k]
    unit = f" [{shown_unit}]" if shown_unit else ""
    out = []
    for req in doc["requirements"]:
        # a model with a test matrix: beside the model's own, a series per case the requirement judges
        cases = [c["id"] for c in doc.get("test_cases", []) if req["id"] in c["requirements"]]
        series = []
        for combo in itertools.product(*([v["text"] for v in lv["values"]] for lv in others)):
            fixed = dict(zip((lv["path"] for lv in others), combo, strict=True))
            label = ", ".join(f"{p.rsplit('.', 1)[-1]}={v}" for p, v in fixed.items())
            chosen = [
                {**c, "x": position[c["values"][xl["path"]]]}
                for c in doc["configurations"]
                if all(c["values"][p] == v for p, v in fixed.items())
            ]
            series.append({"label": label or ("model" if cases else ""), "points": _points(chosen, req["id"])})
            for case in cases:
                entries = [
                    {**c, "requirements": next(k for k in c["test_cases"] if k["id"] == case)["requirements"]}
                    for c in chosen
                ]
                name = f"test case {case}" + (f", {label}" if label else "")
                series.append({"label": name, "points": _points(entries, req["id"])})
        title = f"{req['id']}: violation rate against {xl['path']}"
        out.append(
            {
                "id": req["id"],
                "level": req["level"],
                "title": title,
                "anchor": anchor("req", req["id"]),
                "file": figure_file(f"sweep-{anchor('req', req['id'])}"),
                "svg": lever_chart(
                    series,
                    title=title,
                    axis=xl["path"] + unit,
                    max_rate=req["max_violation_rate"],
                    categories=None if numeric else [v["text"] for v in xl["values"]],
                ),
            }
        )
    return out


def case_chart(rows: Sequence[Mapping[str, Any]], cases: Sequence[str], title: str) -> str:
    """The test matrix along the sweep: a column per configuration (``label``), a row per
    test case and one for the configuration's overall verdict, each cell filled by its
    verdict (``verdicts``: case id -> verdict, ``verdict``: the overall one)."""
    L, T, cw, rh = 20 + max(text_width(t, 11.5) for t in (*cases, "overall")), 40.0, 44.0, 22.0
    W, H = max(L + cw * len(rows) + 16, 350.0), T + rh * (len(cases) + 1) + 64  # the legend's width at least
    body = []
    for k, verdict in enumerate(("pass", "fail", "inconclusive")):
        cx = 16 + k * 110
        body.append(el("rect", x=cx, y=10.0, width=12.0, height=12.0, fill=VERDICT_FILL[verdict], stroke=INK))
        body.append(text_el(cx + 18, 20, verdict, fill=INK, font_size="11.5"))
    for j, name in enumerate(("overall", *cases)):
        y = T + j * rh
        body.append(text_el(L - 8, y + rh / 2 + 4, name, text_anchor="end", fill=INK, font_size="11.5"))
        for i, row in enumerate(rows):
            verdict = row["verdict"] if j == 0 else row["verdicts"][name]
            body.append(
                el(
                    "rect",
                    x=L + i * cw + 1,
                    y=y + 1,
                    width=cw - 2,
                    height=rh - 2,
                    fill=VERDICT_FILL.get(verdict, MUTED),
                    stroke=INK if j == 0 else GRID,
                    stroke_width="0.8",
                )
            )
    for i, row in enumerate(rows):
        x, y = L + i * cw + cw / 2, T + rh * (len(cases) + 1) + 8
        body.append(text_el(x, y, row["label"], fill=INK, font_size="10.5", transform=f"rotate(40 {x:.2f} {y:.2f})"))
    return svg(W, H, title, "".join(body), "Verdict of each test case and of the configuration, per configuration.")


def build_context(doc: Mapping[str, Any]) -> dict[str, Any]:
    """The format-neutral context of the sweep templates."""
    deciding = [r for r in doc["requirements"] if r["level"] != "budget"]
    cases = [c["id"] for c in doc.get("test_cases", [])]  # a model with a test matrix only
    rows = []
    for c in doc["configurations"]:
        by_id = {r["id"]: r for r in c["requirements"]}
        rows.append(
            {
                "values": [c["values"][lv["path"]] for lv in doc["levers"]],
                "label": ", ".join(c["values"][lv["path"]] for lv in doc["levers"]),
                "verdict": c["verdict"],
                "cells": [by_id[r["id"]] for r in doc["requirements"]],
                "cases": c.get("test_cases", []),
                "verdicts": {k["id"]: k["verdict"] for k in c.get("test_cases", [])},
                "failing": c.get("failing_test_cases", []),
            }
        )
    sections = list(SECTIONS)
    matrix = None
    if cases:
        sections.insert(2, MATRIX_SECTION)
        title = "Test cases per configuration"
        matrix = {
            "title": title,
            "anchor": anchor("fig", "test-matrix"),
            "file": figure_file("sweep-test-matrix"),
            "svg": case_chart(rows, cases, title),
        }
    return {
        "doc": doc,
        "sections": sections,
        "section": {sec["id"]: sec for sec in sections},
        "test_cases": doc.get("test_cases", []),
        "matrix_figure": matrix,
        "meta": {
            "path": doc["model"]["path"],
            "name": doc["model"].get("name") or Path(doc["model"]["path"]).stem,  # older sweep.json: no name
            "sha256": doc["model"]["sha256"],
            "tool": doc["tool"],
            "seed": doc["seed"],
            "runs": doc["runs"],
            "created": doc["created"],
        },
        "levers": doc["levers"],
        "lever_heads": [lv["path"] for lv in doc["levers"]],
        "requirements": doc["requirements"],
        "deciding": deciding,
        "rows": rows,
        "figures": figures(doc),
        "passing": [r for r in rows if r["verdict"] == "pass"],
    }


def render(fmt: str, doc: Mapping[str, Any]) -> str:
    """The sweep dossier as HTML (``"html"``) or Markdown (``"md"``)."""
    if fmt not in ("html", "md"):
        raise ValueError(f"unknown dossier format {fmt!r}")
    text = environment(fmt).get_template(f"sweep.{fmt}.j2").render(**build_context(doc))
    return re.sub(r"\n{3,}", "\n\n", text) if fmt == "md" else text


#: what a sweep directory may hold (it is replaced whole)
owned = owned_by(("sweep.json", "sweep.html", "sweep.md"))


def write(doc: Mapping[str, Any], out_dir: Path, document_text: str | None = None) -> list[Path]:
    """Write ``sweep.html``, ``sweep.md``, the Markdown's SVG files and, when given,
    ``document_text`` as ``sweep.json``: everything rendered first, then written as
    the directory ``out_dir``, replaced whole (:func:`aebcheck.outdir.replace_directory`;
    OutDirError for a directory that holds other files or is in use)."""
    outputs = {fig["file"]: fig["svg"] for fig in figures(doc)}
    matrix = build_context(doc)["matrix_figure"]
    if matrix is not None:
        outputs[matrix["file"]] = matrix["svg"]
    outputs.update({f"sweep.{fmt}": render(fmt, doc) for fmt in ("html", "md")})
    if document_text is not None:
        outputs["sweep.json"] = document_text
    replace_directory(out_dir, {rel: text.encode("utf-8") for rel, text in outputs.items()}, owned)
    return [Path(out_dir) / rel for rel in outputs]
