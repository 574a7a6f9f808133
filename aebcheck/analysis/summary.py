"""Summaries and histograms of a measured quantity, for the verdict table and the dossier.

Both ignore runs where the quantity is missing (a needed step never occurred);
those are counted separately. The histogram's binning is deterministic and puts
the constraint's limit on a bin edge, with bins closed on the limit's passing
side, so that the bins beyond the limit hold exactly the violating runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from aebcheck.analysis.evaluate import Evaluation, tolerance_band

#: about this many bins across the span of the data and the limit
TARGET_BINS = 40
_NICE = (1.0, 2.0, 2.5, 5.0)


@dataclass(frozen=True)
class Summary:
    """Order statistics of the measured values (None when there are none).

    Percentiles use linear interpolation between order statistics (numpy's
    default), so they are deterministic functions of the values.
    """

    count: int
    min: float | None = None
    p1: float | None = None
    p50: float | None = None
    p99: float | None = None
    max: float | None = None
    mean: float | None = None


@dataclass(frozen=True)
class Histogram:
    """Counts per bin; ``len(edges) == len(counts) + 1``.

    ``closed`` says which end of each bin is inclusive: ``"left"`` bins are
    ``[e_i, e_i+1)``, ``"right"`` bins ``(e_i, e_i+1]``. ``threshold`` (the
    limit, an edge) is None only when there are no values.
    """

    edges: tuple[float, ...]
    counts: tuple[int, ...]
    closed: Literal["left", "right"]
    threshold: float | None


def measured(ev: Evaluation) -> np.ndarray:
    """The finite values of the runs where nothing was missing."""
    v: np.ndarray = ev.values[~ev.missing]
    finite: np.ndarray = v[np.isfinite(v)]
    return finite


def summarize(ev: Evaluation) -> Summary:
    """min, p1, p50, p99, max and mean of :func:`measured`."""
    v = measured(ev)
    if v.size == 0:
        return Summary(0)
    p1, p50, p99 = (float(x) for x in np.percentile(v, [1.0, 50.0, 99.0]))
    return Summary(int(v.size), float(v.min()), p1, p50, p99, float(v.max()), float(v.mean()))


def nice_width(span: float, bins: int = TARGET_BINS) -> float:
    """The smallest ``m * 10^e`` (m in 1, 2, 2.5, 5) that covers ``span`` in ``bins`` bins."""
    raw = span / bins
    if raw <= 0.0 or not math.isfinite(raw):
        raise ValueError(f"span must be positive and finite, got {span}")
    exponent = math.floor(math.log10(raw))
    for e in (exponent - 1, exponent, exponent + 1):
        for m in _NICE:
            w = m * 10.0**e
            if w >= raw * (1.0 - 1e-12):
                return w
    return 10.0 ** (exponent + 1)  # pragma: no cover - the loop always returns


def _snap(v: np.ndarray, limit: float | None, side: Literal["lower", "upper"], exact: bool) -> np.ndarray:
    """Values that pass only by the tolerance band are drawn on the limit."""
    if limit is None or exact:
        return v
    band = tolerance_band(limit)
    near = (v < limit) & (v >= limit - band) if side == "lower" else (v > limit) & (v <= limit + band)
    return np.where(near, limit, v)


def histogram(ev: Evaluation, bins: int = TARGET_BINS) -> Histogram:
    """Bins of nice width aligned on the limit, covering the data and the limit.

    For a lower limit (violated below) bins are closed on the left, so a value
    equal to the limit lands above it; for an upper limit they are closed on
    the right. With both limits, the width divides their distance so both are
    edges (closed left).
    """
    v = measured(ev)
    lower, upper = ev.lower, ev.upper
    threshold = lower if lower is not None else upper
    if v.size == 0 or threshold is None:
        return Histogram((), (), "left", threshold)
    closed: Literal["left", "right"] = "left" if lower is not None else "right"
    v = _snap(_snap(v, lower, "lower", ev.exact), upper, "upper", ev.exact)
    lo = min(float(v.min()), threshold, upper if upper is not None else threshold)
    hi = max(float(v.max()), threshold, upper if upper is not None else threshold)
    span = hi - lo
    if span == 0.0:
        span = max(abs(threshold), 1.0) * bins / 100.0  # one bin of about 1 % of the value
    width = nice_width(span, bins)
    if lower is not None and upper is not None and upper > lower:
        width = (upper - lower) / math.ceil((upper - lower) / width)
    # generous index range, trimmed below to the data and the limit
    k_lo = math.floor((lo - threshold) / width) - 1
    k_hi = math.ceil((hi - threshold) / width) + 1
    ks = np.arange(k_lo, k_hi + 1)
    edges = threshold + ks * width
    edges[ks == 0] = threshold  # exactly
    side: Literal["left", "right"] = "right" if closed == "left" else "left"
    idx = np.searchsorted(edges, v, side=side) - 1
    counts = np.bincount(idx, minlength=len(edges) - 1)[: len(edges) - 1]
    zero = int(-k_lo)  # index of the threshold edge
    first = min(zero, int(np.nonzero(counts)[0][0]))
    last = max(zero, int(np.nonzero(counts)[0][-1]) + 1)
    if upper is not None and lower is not None:
        last = max(last, int(np.searchsorted(edges, upper - width / 2)) + 1)
    return Histogram(
        tuple(float(e) for e in edges[first : last + 1]), tuple(int(c) for c in counts[first:last]), closed, threshold
    )
