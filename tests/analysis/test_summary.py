"""Summaries and histograms: order statistics, limit on an edge, clean violating side."""

from __future__ import annotations

import numpy as np
import pytest

from aebcheck.analysis.evaluate import evaluate
from aebcheck.analysis.summary import histogram, nice_width, summarize
from aebcheck.model.types import DecelerationConstraint, LatencyConstraint, QuantityConstraint
from aebcheck.sim.trace import NEVER

MS = 1_000_000


def _lead_batch(batch_of, leads_ns):
    return batch_of({"t1": [0] * len(leads_ns), "t2": list(leads_ns)})


def test_summary_excludes_missing(batch_of):
    leads = [int(x) * MS for x in np.arange(100, 1100, 10)] + [NEVER]
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS), _lead_batch(batch_of, leads))
    s = summarize(ev)
    v = np.arange(100, 1100, 10, dtype=float)
    assert s.count == 100 and (s.min, s.max) == (100.0, 1090.0)
    assert s.p1 == pytest.approx(np.percentile(v, 1)) and s.p50 == pytest.approx(595.0)
    assert s.p99 == pytest.approx(np.percentile(v, 99)) and s.mean == pytest.approx(595.0)


def test_summary_of_nothing(batch_of):
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=1), _lead_batch(batch_of, [NEVER, NEVER]))
    assert summarize(ev).count == 0 and summarize(ev).min is None
    h = histogram(ev)
    assert h.edges == () and h.counts == ()


def test_nice_width():
    assert nice_width(800.0, 40) == 20.0
    assert nice_width(81.0, 40) == 2.5
    assert nice_width(0.003, 40) == pytest.approx(1e-4)
    with pytest.raises(ValueError):
        nice_width(0.0)


def test_lower_limit_histogram_violating_side_is_clean(batch_of):
    rng = np.random.default_rng(3)
    leads = list(rng.integers(300, 1000, 500) * MS) + [800 * MS] * 7 + [NEVER]
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS), _lead_batch(batch_of, leads))
    h = histogram(ev)
    edges = np.array(h.edges)
    assert 800.0 in h.edges and h.closed == "left" and h.threshold == 800.0
    assert len(h.edges) == len(h.counts) + 1 and sum(h.counts) == 507
    assert np.all(np.diff(edges) > 0)
    below = sum(c for c, right in zip(h.counts, edges[1:], strict=True) if right <= 800.0)
    assert below == ev.violations - ev.missing_count  # bins under the limit hold exactly the violations
    assert edges[0] <= 300 and edges[-1] > 999


def test_upper_limit_histogram_is_closed_right(batch_of):
    leads = [450 * MS] * 4 + [451 * MS] * 2 + [100 * MS]
    b = batch_of({"a": [0] * 7, "b": leads})
    ev = evaluate(LatencyConstraint(from_step="a", to_step="b", max_ns=450 * MS), b)
    h = histogram(ev)
    assert h.closed == "right" and 450.0 in h.edges
    above = sum(c for c, left in zip(h.counts, h.edges[:-1], strict=True) if left >= 450.0)
    assert above == 2 == ev.violations


def test_constant_values_on_the_limit_and_tolerance_snap(batch_of):
    dt = 7_200_000_000
    speeds = [28.8, 28.8 * (1 - 0.5e-9)]  # exactly 4, and 4 within the tolerance
    b = batch_of({"t3": [0, 0], "t4": [dt, dt]}, speed={"t3": speeds, "t4": [0, 0]})
    ev = evaluate(DecelerationConstraint("t3", "t4", 4.0), b)
    assert not ev.violated.any()
    h = histogram(ev)
    assert h.edges[0] == 4.0 and h.counts == (2,)  # both drawn on the passing side of the limit


def test_two_limits_are_both_edges(batch_of):
    b = batch_of({"s": [1] * 5}, speed={"s": [9.0, 10.0, 15.0, 20.0, 21.0]})
    h = histogram(evaluate(QuantityConstraint(step="s", quantity="speed", min=10.0, max=20.0), b))
    assert 10.0 in h.edges and any(e == pytest.approx(20.0) for e in h.edges)
    assert sum(h.counts) == 5


def test_histogram_is_deterministic(batch_of):
    leads = list(np.random.default_rng(1).integers(0, 2000, 300) * MS)
    ev = evaluate(LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS), _lead_batch(batch_of, leads))
    assert histogram(ev) == histogram(ev)
