"""Bounds of chains: hand-computed cases and the baseline's budgets."""

import numpy as np

from aebcheck.analysis.analytic.bounds import (
    chain_bounds,
    classify,
    davare_bound,
    duerr_bound,
    enumerate_latencies,
    free_phase_bounds,
)
from aebcheck.analysis.analytic.paths import ChainPath, Stage, resolve
from aebcheck.model import types as t

MS = 1_000_000


def _p(fid, period, phase, c):
    return Stage(fid, period, t.Fixed(phase), c, c)


def test_enumeration_hand_computed():
    # source every 100 ms at 0; reader every 40 ms at 5 ms, 30 ms execution:
    # t=0 -> read 5 -> out 35; t=100 -> read 125 -> out 155: latencies 35 and 55 ms
    path = ChainPath(("a", "b"), (_p("b", 40 * MS, 5 * MS, 30 * MS),), (_p("a", 100 * MS, 0, 0),), "output")
    lat = enumerate_latencies(path)
    assert sorted(lat.tolist()) == [35 * MS, 55 * MS]
    b = chain_bounds(path)
    assert (b.best_ns, b.worst_ns) == (35 * MS, 55 * MS)  # fixed phases: the enumeration is exact
    assert b.enumeration.hyperperiod_ns == 200 * MS and b.enumeration.instants == 2


def test_reading_at_the_arrival_instant_sees_the_value():
    # data published at 40 ms is read by an activation at 40 ms (at or before)
    path = ChainPath(("a", "b"), (_p("b", 40 * MS, 0, 0),), (_p("a", 40 * MS, 0, 40 * MS),), "output")
    assert enumerate_latencies(path).tolist() == [0]


def test_free_phase_bounds_and_published_bounds():
    stages = (
        Stage("tp", 40 * MS, t.UniformTime(0, 40 * MS - 1), 30 * MS, 30 * MS),
        Stage("ca", None, None, 10 * MS, 10 * MS, 2 * MS, 3 * MS, inherited_period_ns=40 * MS),
        Stage("bc", 10 * MS, t.UniformTime(0, 10 * MS - 1), 0, 0, include_exec=False),
    )
    path = ChainPath(("tp", "ca", "bc"), stages)
    assert free_phase_bounds(path) == (42 * MS, 93 * MS - 2)  # waits 0 / T - 1 ns
    assert duerr_bound(path) == 40 * MS + 30 * MS + 13 * MS + 10 * MS
    assert davare_bound(path) == duerr_bound(path) + 40 * MS  # the triggered stage is charged its stream's period


def test_non_harmonic_fixed_phases():
    path = ChainPath(
        ("a", "b", "c"),
        (_p("b", 30 * MS, 7 * MS, 4 * MS), _p("c", 70 * MS, 11 * MS, 2 * MS)),
        (_p("a", 20 * MS, 0, 1 * MS),),
        "output",
    )
    lat = enumerate_latencies(path)
    assert lat.size == 420 // 20  # lcm(20, 30, 70) = 420 ms

    # brute force: every source job, by hand-rolled "first activation at or after"
    def nxt(x, T, ph):
        return ph + -(-(x - ph) // T) * T

    ref = []
    for k in range(lat.size):
        s = k * 20 * MS + 1 * MS
        b = nxt(s, 30 * MS, 7 * MS) + 4 * MS
        c = nxt(b, 70 * MS, 11 * MS) + 2 * MS
        ref.append(c - s)
    assert np.array_equal(np.sort(lat), np.sort(ref))


def test_classify():
    assert classify(10, 20, None, 20) == "feasible"
    assert classify(21, 30, None, 20) == "infeasible"
    assert classify(10, 30, None, 20) == "depends on phase"
    assert classify(800, 810, 800, None) == "feasible"
    assert classify(700, 790, 800, None) == "infeasible"


def test_baseline_budget_paths(baseline):
    det = resolve(baseline, "acquired", "detected")
    assert det.kind == "timing" and det.given_detection
    b = chain_bounds(det.path)
    assert (b.best_ns, b.worst_ns, b.duerr_ns, b.davare_ns) == (10 * MS, 10 * MS, 10 * MS, 110 * MS)
    trj = chain_bounds(resolve(baseline, "tracking", "predicted").path)
    assert (trj.best_ns, trj.worst_ns) == (30 * MS, 30 * MS)
    # detected -> tracking: the prediction's sampling wait, 0 .. 40 ms - 1 ns
    wait = chain_bounds(resolve(baseline, "detected", "tracking").path)
    assert (wait.best_ns, wait.worst_ns, wait.duerr_ns) == (0, 40 * MS - 1, 40 * MS)
    # brake request -> brake onset: the brake control's sampling wait
    bo = chain_bounds(resolve(baseline, "brake_requested", "brake_onset").path)
    assert (bo.best_ns, bo.worst_ns) == (0, 10 * MS - 1)


def test_pair_kinds(baseline):
    assert resolve(baseline, "t1", "t2").kind == "no-path"
    assert resolve(baseline, "in_range", "acquired").kind == "scenario"
    assert resolve(baseline, "acquired", "warned").kind == "decision"
    assert resolve(baseline, "brake_onset", "standstill").kind == "physics"
