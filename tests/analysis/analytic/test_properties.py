"""Randomised chains (hypothesis): enumeration against the bounds."""

from hypothesis import given, settings
from hypothesis import strategies as st

from aebcheck.analysis.analytic.bounds import davare_bound, duerr_bound, enumerate_latencies, free_phase_bounds
from aebcheck.analysis.analytic.paths import ChainPath, Stage
from aebcheck.model import types as t

MS = 1_000_000


@st.composite
def chains(draw):
    src_period = draw(st.integers(1, 12)) * MS
    src = Stage("s0", src_period, t.UniformTime(0, src_period - 1), 0, 0)
    stages = []
    for i in range(draw(st.integers(1, 4))):
        lo = draw(st.integers(0, 5)) * MS
        hi = lo + draw(st.integers(0, 3)) * MS
        llo = draw(st.integers(0, 2)) * MS
        link = (llo, llo + draw(st.integers(0, 2)) * MS)
        if draw(st.booleans()):
            T = draw(st.integers(1, 13)) * MS  # non-harmonic on purpose
            stages.append(Stage(f"s{i + 1}", T, t.UniformTime(0, T - 1), lo, hi, *link))
        else:
            stages.append(Stage(f"s{i + 1}", None, None, lo, hi, *link, inherited_period_ns=src_period))
    phases = {s.function: draw(st.integers(0, s.period_ns - 1)) for s in [src, *stages] if s.periodic}
    return ChainPath(tuple(s.function for s in [src, *stages]), tuple(stages), (src,), "output"), phases


@settings(max_examples=150, deadline=None)
@given(chains())
def test_enumeration_within_bounds(case):
    path, phases = case
    best, worst = free_phase_bounds(path)
    lo, hi = enumerate_latencies(path, phases, 0), enumerate_latencies(path, phases, 1)
    assert lo is not None and hi is not None
    assert best <= lo.min() and hi.max() <= worst
    assert (lo <= hi).all()  # monotone in execution and link times
    assert davare_bound(path) >= duerr_bound(path) >= worst


@settings(max_examples=60, deadline=None)
@given(chains())
def test_free_start_extremes_within_bounds(case):
    path, phases = case
    free = ChainPath(path.functions, path.stages, (), "output")  # no grid: the start is free
    best, worst = free_phase_bounds(free)
    lat = enumerate_latencies(free, phases, 1)
    assert best <= lat.min() and lat.max() <= worst
    if all(s.periodic for s in free.stages) and len(free.stages) == 1:
        assert lat.max() == worst  # the start 1 ns after an activation waits T - 1 ns
