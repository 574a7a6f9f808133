"""Structure diagrams of the dossier, drawn from the model document (plain data).

* :func:`chain_figures` - event chains: steps as boxes, causal dependencies
  as arrows; a white-box chain is drawn under the black-box chain it refines,
  each black-box step above the white-box step that realizes it and joined to
  it by a dashed refinement line.
* :func:`swimlanes` - the architecture: one lane per component, its functions
  as boxes with activation and execution time, data flow as arrows, link
  latency on arrows that cross components.

Layout is a deterministic layering: a step's column is its longest causal
distance from a root; rows are assigned in document order.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from aebcheck.model.units import UnitError, format_ns, period_ns
from aebcheck.report.ids import anchor
from aebcheck.report.svg import (
    ACCENT,
    GRID,
    INK,
    MUTED,
    OK_FILL,
    arrow,
    el,
    line,
    num,
    rect,
    svg,
    text_el,
    text_width,
)

BOX_W, BOX_H, COL_W, ROW_H = 108.0, 46.0, 132.0, 66.0
WB_FILL, BB_FILL, LANE_FILL = "#eef3fa", "#fdf3e1", "#f6f7f9"


def _layers(nodes: list[str], parents: Mapping[str, list[str]]) -> tuple[dict[str, int], dict[str, int]]:
    """Column (longest path from a root) and row of each node; cycles are cut."""
    col: dict[str, int] = {}

    def depth(n: str, seen: frozenset[str]) -> int:
        if n not in col:
            ps = [p for p in parents.get(n, []) if p in nodes and p not in seen]
            col[n] = 1 + max((depth(p, seen | {n}) for p in ps), default=-1)
        return col[n]

    for n in nodes:
        depth(n, frozenset())
    row: dict[str, int] = {}
    taken: set[tuple[int, int]] = set()
    for n in sorted(nodes, key=lambda n: (col[n], nodes.index(n))):
        wanted = [row[p] for p in parents.get(n, []) if p in row]
        r = next((w for w in wanted if (col[n], w) not in taken), None)
        if r is None:
            r = 0
            while (col[n], r) in taken:
                r += 1
        row[n] = r
        taken.add((col[n], r))
    return col, row


def _short_function(doc: Mapping[str, Any], fid: str) -> str:
    """``f_WA`` from a title like "Warning Assessment (f_WA)", else the id."""
    title = str(doc.get("functions", {}).get(fid, {}).get("title", ""))
    if title.endswith(")") and "(" in title:
        return title[title.rindex("(") + 1:-1]
    return fid


def _box(x: float, y: float, title: str, sub: str, fill: str, href: str | None = None) -> str:
    size = 12.0 if text_width(title, 12) * 1.08 <= BOX_W - 8 else max(8.0, (BOX_W - 8) / (len(title) * 0.63))
    inner = (rect(x, y, BOX_W, BOX_H, rx="5", fill=fill, stroke=INK, stroke_width="1.1")
             + text_el(x + BOX_W / 2, y + 19, title, text_anchor="middle", font_weight="bold",
                       font_size=f"{size:.1f}", fill=INK))
    if sub:
        sub_size = 10.0 if text_width(sub, 10) <= BOX_W - 6 else max(7.0, (BOX_W - 6) / (len(sub) * 0.58))
        inner += text_el(x + BOX_W / 2, y + 35, sub, text_anchor="middle", font_size=f"{sub_size:.1f}", fill=MUTED)
    return el("a", inner, href=href) if href else inner


def _edge(a: tuple[float, float], b: tuple[float, float]) -> str:
    """Arrow from box at ``a`` to box at ``b`` (top-left corners). Along a row,
    an arrow that would pass through other boxes arcs over them instead."""
    (ax, ay), (bx, by) = a, b
    if abs(ay - by) < 1 and bx - ax > COL_W * 1.5:
        lift = ay - 8 - min((bx - ax) / COL_W, 6) * 2.5
        sx, ex = ax + BOX_W * 0.7, bx + BOX_W * 0.3
        return (el("polyline", points=f"{num(sx)},{num(ay)} {num(sx)},{num(lift)} {num(ex)},{num(lift)} "
                   f"{num(ex)},{num(ay - 7)}", fill="none", stroke=INK, stroke_width="1.2")
                + arrow(ex, ay - 7.5, ex, ay))
    if abs(ay - by) < 1 and bx > ax:
        return arrow(ax + BOX_W, ay + BOX_H / 2, bx, by + BOX_H / 2)
    if bx > ax:
        return arrow(ax + BOX_W, ay + BOX_H / 2, bx, by + BOX_H / 2)
    return arrow(ax + BOX_W / 2, ay + BOX_H, bx + BOX_W / 2, by)


def _steps(chain: Mapping[str, Any]) -> tuple[list[str], dict[str, list[str]]]:
    steps = chain.get("steps", {}) or {}
    return list(steps), {s: list((v or {}).get("depends_on", []) or []) for s, v in steps.items()}


def _chain_boxes(doc: Mapping[str, Any], cid: str, y0: float, x_of: dict[str, float] | None = None
                 ) -> tuple[str, dict[str, tuple[float, float]], float]:
    chain = doc["chains"][cid]
    nodes, parents = _steps(chain)
    col, row = _layers(nodes, parents)
    white = chain.get("view") == "white-box"
    pos: dict[str, tuple[float, float]] = {}
    used: dict[float, int] = {}
    for n in nodes:
        if x_of and n in x_of:
            x = x_of[n]
            k = used.get(x, 0)
            used[x] = k + 1
            pos[n] = (x, y0 + k * ROW_H)
        else:
            pos[n] = (20 + col[n] * COL_W, y0 + row[n] * ROW_H)
    out = []
    for n in nodes:
        for p in parents[n]:
            if p in pos:
                out.append(_edge(pos[p], pos[n]))
    for n in nodes:
        obs = (chain["steps"][n] or {}).get("observes") or {}
        if "function" in obs:
            sub = f"{_short_function(doc, obs['function'])} \u00b7 {obs.get('event', '')}"
            if obs.get("at") == "activation":
                sub += " (act.)"
        elif "scenario" in obs:
            sub = f"scenario \u00b7 {obs['scenario']}"
        else:
            sub = "black-box step" if not white else ""
        out.append(_box(*pos[n], n, sub, WB_FILL if white else BB_FILL, href="#" + anchor("step", n)))
    height = max(y for _, y in pos.values()) + BOX_H - y0 if pos else 0.0
    return "".join(out), pos, height


def _label(x: float, y: float, content: str) -> str:
    return text_el(x, y, content, font_weight="bold", font_size="12.5", fill=INK)


def chain_figures(doc: Mapping[str, Any]) -> list[dict[str, str]]:
    """One figure per white-box chain (with its refined black-box chain above it)
    and one per remaining chain. Each: ``{"id", "title", "svg"}``."""
    chains = doc.get("chains", {}) or {}
    figures, drawn = [], set()
    for cid, chain in chains.items():
        if chain.get("view") != "white-box":
            continue
        body, wpos, wh = _chain_boxes(doc, cid, 0.0)
        bb = chain.get("refines")
        top = ""
        if bb in chains:
            realizes = chain.get("realizes", {}) or {}
            x_of = {b: wpos[w][0] for b, w in realizes.items() if w in wpos}
            btxt, bpos, bh = _chain_boxes(doc, bb, 52.0, x_of)
            shift = 52.0 + bh + 56.0
            body, wpos, wh = _chain_boxes(doc, cid, shift)
            maps = []
            for b, w in realizes.items():
                if b in bpos and w in wpos:
                    (bx, by), (wx, wy) = bpos[b], wpos[w]
                    maps.append(line(bx + BOX_W / 2, by + BOX_H, wx + BOX_W / 2, wy, stroke=ACCENT,
                                     stroke_width="1.6", stroke_dasharray="4 3"))
            top = (_label(20, 22, f"black-box chain {bb}: {chains[bb].get('title', '')}")
                   + _label(20, shift - 14, f"white-box chain {cid}: {chain.get('title', '')}")
                   + "".join(maps) + btxt)
            drawn.add(bb)
            total_h = shift + wh + 46
        else:
            top = _label(20, 22, f"white-box chain {cid}: {chain.get('title', '')}")
            body = _chain_boxes(doc, cid, 34.0)[0]
            total_h = 34.0 + wh + 46
        width = max((x for x, _ in wpos.values()), default=0) + BOX_W + 20
        legend_y = total_h - 14
        legend = (arrow(20, legend_y - 4, 52, legend_y - 4) + text_el(58, legend_y, "causal dependency", font_size="11", fill=INK)
                  + line(190, legend_y - 4, 222, legend_y - 4, stroke=ACCENT, stroke_width="1.6", stroke_dasharray="4 3")
                  + text_el(228, legend_y, "realized by (refinement)", font_size="11", fill=INK))
        title = f"Event chain {cid} refining {bb}" if bb in chains else f"Event chain {cid}"
        figures.append({"id": cid, "title": title,
                        "svg": svg(max(width, 420.0), total_h, title, top + body + legend)})
        drawn.add(cid)
    for cid, chain in chains.items():
        if cid in drawn:
            continue
        body, pos, h = _chain_boxes(doc, cid, 34.0)
        width = max((x for x, _ in pos.values()), default=0) + BOX_W + 20
        title = f"Event chain {cid}"
        figures.append({"id": cid, "title": title, "svg": svg(
            max(width, 420.0), 34.0 + h + 20, title,
            _label(20, 22, f"{chain.get('view', '')} chain {cid}: {chain.get('title', '')}") + body)})
    return figures


def _wrap(text: str, width: int) -> list[str]:
    """Greedy word wrap into lines of at most ``width`` characters (long words kept whole)."""
    lines: list[str] = []
    for word in text.split():
        if lines and len(lines[-1]) + 1 + len(word) <= width:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return lines


def describe_activation(raw: Any) -> str:
    """``"periodic 10 Hz, random phase"`` / ``"triggered"`` from the document form."""
    if raw == "triggered" or raw is None:
        return "triggered"
    periodic = raw.get("periodic", {}) if isinstance(raw, Mapping) else {}
    rate = str(periodic.get("frequency", periodic.get("period", "?")))
    try:  # show both forms: "10 Hz (100 ms)"
        other = format_ns(period_ns(rate)) if "frequency" in periodic else f"{1e9 / period_ns(rate):.4g} Hz"
        rate = f"{rate} ({other})"
    except (UnitError, ZeroDivisionError):
        pass
    phase = periodic.get("phase", "random")
    phase_txt = "random phase" if phase == "random" else f"phase {describe_time(phase)}"
    return f"periodic {rate}, {phase_txt}"


def describe_time(raw: Any) -> str:
    """``"10 ms"`` or ``"uniform 5 ms..10 ms"`` from the document form."""
    if isinstance(raw, Mapping) and "uniform" in raw:
        return f"uniform {raw['uniform'].get('min')}\u2026{raw['uniform'].get('max')}"
    return str(raw)


def swimlanes(doc: Mapping[str, Any]) -> str:
    """The architecture as swim lanes: components x functions, data flow arrows."""
    functions = doc.get("functions", {}) or {}
    components = list((doc.get("components", {}) or {}).keys())
    for f in functions.values():  # a function on an undeclared component still gets a lane
        if f.get("component") not in components:
            components.append(f.get("component"))
    names = list(functions)
    col, _ = _layers(names, {f: list(v.get("inputs", []) or []) for f, v in functions.items()})
    FW, FH, CW, LABEL_W, PAD = 236.0, 64.0, 266.0, 150.0, 14.0
    stack: dict[tuple[str, int], int] = {}
    slot: dict[str, int] = {}
    for f in names:
        key = (functions[f].get("component"), col[f])
        slot[f] = stack.get(key, 0)
        stack[key] = slot[f] + 1
    lane_y, y = {}, 10.0
    for c in components:
        rows = max([stack.get((c, k), 0) for k in set(col.values())] + [1])
        lane_y[c] = (y, rows * (FH + PAD) + PAD)
        y += lane_y[c][1] + 6
    width = LABEL_W + (max(col.values(), default=0) + 1) * CW + 10
    out = []
    comps = doc.get("components", {}) or {}
    for c in components:
        ly, lh = lane_y[c]
        out.append(rect(4, ly, width - 8, lh, fill=LANE_FILL, stroke=GRID, stroke_width="1"))
        out.append(text_el(14, ly + 22, str(c), font_weight="bold", font_size="12.5", fill=INK))
        info = comps.get(c, {}) or {}
        for k, t in enumerate(_wrap(str(info.get("title", "")), 22) + [f"({info.get('kind')})"] * bool(info.get("kind"))):
            out.append(text_el(14, ly + 38 + 13 * k, t, font_size="10.5", fill=MUTED))
    pos = {}
    for f in names:
        ly, _ = lane_y[functions[f].get("component")]
        pos[f] = (LABEL_W + col[f] * CW, ly + PAD + slot[f] * (FH + PAD))
    latency = {}
    for link in (doc.get("links", {}) or {}).values():
        latency[(link.get("from"), link.get("to"))] = describe_time(link.get("latency", "0 ms"))
    for f in names:
        for src in functions[f].get("inputs", []) or []:
            if src not in pos:
                continue
            (ax, ay), (bx, by) = pos[src], pos[f]
            if bx > ax:
                out.append(arrow(ax + FW, ay + FH / 2, bx, by + FH / 2, color=OK_FILL, width=1.5))
            else:
                out.append(arrow(ax + FW / 2, ay + FH, bx + FW / 2, by, color=OK_FILL, width=1.5))
            pair = (functions[src].get("component"), functions[f].get("component"))
            if pair[0] != pair[1]:
                mx, my = (ax + FW + bx) / 2, (ay + by + FH) / 2
                lat = latency.get(pair, "no link")
                out.append(text_el(mx, my - 4, f"link {lat}", text_anchor="middle", font_size="10", fill=MUTED))
    for f in names:
        x, y0 = pos[f]
        spec = functions[f]
        title = str(spec.get("title", f))
        size = 11.5 if text_width(title, 11.5) <= FW - 10 else (FW - 10) / (len(title) * 0.58)
        out.append(el("a", rect(x, y0, FW, FH, rx="5", fill="#ffffff", stroke=INK, stroke_width="1.1")
                      + text_el(x + 8, y0 + 17, title, font_weight="bold", font_size=f"{size:.1f}", fill=INK)
                      + text_el(x + 8, y0 + 34, describe_activation(spec.get("activation")), font_size="10.5", fill=INK)
                      + text_el(x + 8, y0 + 50, f"execution {describe_time(spec.get('execution', '0 ms'))}",
                                font_size="10.5", fill=MUTED), href="#" + anchor("function", f)))
    title = "Architecture: functions on components (swim lanes)"
    return svg(width, y + 4, title, "".join(out), "Functions per component with activation and execution time.")
