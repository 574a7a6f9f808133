"""A small SVG writer: elements as escaped strings, numbers in a fixed format.

Deterministic by construction: attributes keep the order they are given in,
numbers are printed with at most two decimals (no locale, no exponent), and no
ids, dates or random salts are emitted, so the same figure gives the same bytes.
Inline SVG in one HTML page shares one id namespace; avoiding ids (arrowheads
are drawn as polygons, not markers) lets any number of figures sit together.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable

#: palette of the dossier (colour-blind safe blue/orange pair, neutral greys)
INK, GRID, MUTED = "#1f2933", "#d9dee3", "#5f6b76"
OK_FILL, BAD_FILL, BAD_ZONE = "#3b6fb6", "#d1495b", "#fbe3e6"
ACCENT = "#e69f00"
FONT = "DejaVu Sans, Helvetica, Arial, sans-serif"


def esc(text: object) -> str:
    """Escape text for XML character data and double-quoted attributes."""
    return str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


def num(x: float) -> str:
    """A coordinate: rounded to 0.01, no trailing zeros, never ``-0``."""
    if not math.isfinite(x):
        raise ValueError(f"non-finite coordinate {x!r}")
    text = f"{round(x, 2):.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _attrs(attrs: dict[str, object]) -> str:
    parts = []
    for key, value in attrs.items():
        if value is None:
            continue
        key = key.rstrip("_").replace("_", "-")  # class_ -> class, font_size -> font-size
        if isinstance(value, float):
            value = num(value)
        parts.append(f' {key}="{esc(value)}"')
    return "".join(parts)


def el(tag: str, *children: str, **attrs: object) -> str:
    """An element; ``children`` are already-rendered strings (use :func:`text_el` for text)."""
    inner = "".join(children)
    if not inner:
        return f"<{tag}{_attrs(attrs)}/>"
    return f"<{tag}{_attrs(attrs)}>{inner}</{tag}>"


def text_el(x: float, y: float, content: object, **attrs: object) -> str:
    """A ``<text>`` with escaped content."""
    return f"<text{_attrs({'x': float(x), 'y': float(y), **attrs})}>{esc(content)}</text>"


def line(x1: float, y1: float, x2: float, y2: float, **attrs: object) -> str:
    return el("line", x1=float(x1), y1=float(y1), x2=float(x2), y2=float(y2), **attrs)


def rect(x: float, y: float, w: float, h: float, **attrs: object) -> str:
    return el("rect", x=float(x), y=float(y), width=float(max(w, 0.0)), height=float(max(h, 0.0)), **attrs)


def polygon(points: Iterable[tuple[float, float]], **attrs: object) -> str:
    return el("polygon", points=" ".join(f"{num(x)},{num(y)}" for x, y in points), **attrs)


def arrow(
    x1: float,
    y1: float,
    x2: float,
    y2: float,
    color: str = INK,
    width: float = 1.2,
    head: float = 7.0,
    dash: str | None = None,
) -> str:
    """A straight arrow from (x1, y1) to the tip (x2, y2), head drawn as a polygon."""
    length = math.hypot(x2 - x1, y2 - y1)
    if length == 0:
        return ""
    ux, uy = (x2 - x1) / length, (y2 - y1) / length
    bx, by = x2 - ux * head, y2 - uy * head  # base of the head
    px, py = -uy * head * 0.45, ux * head * 0.45
    return line(x1, y1, bx, by, stroke=color, stroke_width=float(width), stroke_dasharray=dash) + polygon(
        [(x2, y2), (bx + px, by + py), (bx - px, by - py)], fill=color
    )


def svg(width: float, height: float, title: str, body: str, desc: str = "") -> str:
    """The root element; scales to its container, with an accessible title."""
    head = el("title", esc(title)) + (el("desc", esc(desc)) if desc else "")
    return (
        el(
            "svg",
            head + body,
            xmlns="http://www.w3.org/2000/svg",
            viewBox=f"0 0 {num(width)} {num(height)}",
            width=num(width),
            height=num(height),
            role="img",
            font_family=FONT,
            font_size="12",
            class_="figure",
        )
        + "\n"
    )


def text_width(content: str, size: float) -> float:
    """A conservative estimate of rendered text width (sans-serif, px)."""
    return len(content) * size * 0.58


def nice_ticks(lo: float, hi: float, target: int = 6) -> list[float]:
    """Round tick values covering ``[lo, hi]`` with steps of 1, 2 or 5 x 10^k."""
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError("non-finite axis range")
    if hi <= lo or (hi - lo) / max(target, 1) < sys.float_info.min:  # empty, or too narrow for a log10
        hi = lo + (abs(lo) or 1.0)
    raw = (hi - lo) / max(target, 1)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks, k = [], 0
    while first + k * step <= hi + step * 1e-9:
        ticks.append(round(first + k * step, 12))
        k += 1
    return ticks


def tick_label(value: float, ticks: list[float]) -> str:
    """A tick label with as many decimals as the tick spacing needs (unicode minus)."""
    step = abs(ticks[1] - ticks[0]) if len(ticks) > 1 else 1.0
    decimals = 0
    while decimals < 6 and abs(round(step, decimals) - step) > 1e-9 * max(1.0, step):
        decimals += 1
    text = f"{value:.{decimals}f}"
    return "0" if float(text) == 0 else text.replace("-", "\u2212")
