"""Bisection with three-valued verdicts, adaptive runs and the monotonicity check,
against fake evaluators (pure functions of the candidate index and the runs)."""

import math

import pytest

from aebcheck.levers.search import Point, find_boundary, is_monotone, next_runs


def threshold_evaluator(boundary: int, calls: list, *, grey: int = 0, decide_at: int | None = None):
    """Fail below ``boundary - grey``, pass at or above ``boundary``, inconclusive in
    between unless ``runs >= decide_at`` (then the grey zone resolves to fail)."""

    def evaluate(idx, runs):
        calls.append((idx, runs))
        if idx >= boundary:
            verdict = "pass"
        elif idx >= boundary - grey and (decide_at is None or runs < decide_at):
            verdict = "inconclusive"
        else:
            verdict = "fail"
        return Point(idx, verdict, runs, runs_to_decide=None)

    return evaluate


@pytest.mark.parametrize("boundary", [1, 2, 7, 31, 63])
def test_finds_the_smallest_passing_value_in_log_steps(boundary):
    calls = []
    b = find_boundary(64, threshold_evaluator(boundary, calls), goal="min", runs=100, max_runs=100)
    assert b.found == boundary and b.neighbour == boundary - 1 and b.last_fail == boundary - 1
    assert b.narrowed and b.monotone
    assert len(calls) <= 2 + math.ceil(math.log2(64))
    assert len({idx for idx, _ in calls}) == len(calls)  # no candidate evaluated twice


def test_goal_max_searches_from_the_other_end():
    # passes at small values: largest passing index is 40
    calls = []

    def evaluate(idx, runs):
        calls.append(idx)
        return Point(idx, "pass" if idx <= 40 else "fail", runs)

    b = find_boundary(64, evaluate, goal="max", runs=10, max_runs=10)
    assert (b.found, b.neighbour, b.last_fail, b.narrowed) == (40, 41, 41, True)


def test_whole_range_passes_or_nothing_passes():
    b = find_boundary(10, threshold_evaluator(0, []), runs=10, max_runs=10)
    assert b.found == 0 and b.neighbour is None and b.narrowed
    b = find_boundary(10, threshold_evaluator(99, []), runs=10, max_runs=10)
    assert b.found is None and b.last_fail == 9 and b.narrowed


def test_adaptive_runs_resolve_an_inconclusive_point():
    calls = []
    # index 19..20 are inconclusive below 800 runs; the boundary is 21
    b = find_boundary(32, threshold_evaluator(21, calls, grey=2, decide_at=800), runs=100, max_runs=1000)
    assert b.found == 21 and b.last_fail == 20 and b.narrowed
    runs_at_20 = [r for i, r in calls if i == 20]
    assert runs_at_20 == [100, 200, 400, 800]  # doubled until decided


def test_inconclusive_zone_at_the_cap_gives_an_interval():
    calls = []
    b = find_boundary(32, threshold_evaluator(21, calls, grey=4), runs=100, max_runs=400)
    # 17..20 stay inconclusive: the boundary lies between the last fail (16) and 21
    assert b.found == 21 and b.neighbour == 20 and b.last_fail == 16
    assert not b.narrowed and b.monotone
    assert max(r for _, r in calls) == 400


def test_inconclusive_from_the_first_candidate():
    b = find_boundary(8, threshold_evaluator(5, [], grey=10), runs=10, max_runs=10)
    assert b.found == 5 and b.last_fail is None and not b.narrowed


def test_non_monotone_evidence_is_reported():
    # an inconclusive point below a proven fail: the first bisection sees the inversion
    pattern = {0: "fail", 7: "pass", 3: "inconclusive", 5: "fail", 6: "pass"}
    b = find_boundary(8, lambda i, n: Point(i, pattern[i], n), runs=10, max_runs=10)
    assert b.found == 6 and b.last_fail == 5 and not b.monotone
    # a pass below an inconclusive point: the second bisection (last fail) sees it
    pattern = {0: "fail", 7: "pass", 3: "inconclusive", 5: "pass", 4: "pass", 1: "pass"}
    b = find_boundary(8, lambda i, n: Point(i, pattern[i], n), runs=10, max_runs=10)
    assert b.found == 4 and b.last_fail == 0 and not b.monotone and not b.narrowed


def test_monotonicity_uses_the_latest_evaluation():
    points = [Point(0, "fail", 1), Point(1, "pass", 1), Point(1, "fail", 4), Point(2, "inconclusive", 1)]
    assert is_monotone(points, [0, 1, 2])  # 1 was re-evaluated as fail: fail, fail, inconclusive
    assert not is_monotone(points, [2, 1, 0])


def test_next_runs_policy():
    assert next_runs(Point(0, "inconclusive", 100, 130), 1000) == 200  # at least double
    assert next_runs(Point(0, "inconclusive", 100, 700), 1000) == 700  # what would decide
    assert next_runs(Point(0, "inconclusive", 100, 5000), 1000) == 1000  # capped
    assert next_runs(Point(0, "inconclusive", 1000, 5000), 1000) is None
    assert next_runs(Point(0, "pass", 100), 1000) is None


def test_bad_arguments():
    with pytest.raises(ValueError):
        find_boundary(0, lambda i, n: Point(i, "pass", n), runs=1, max_runs=1)
    with pytest.raises(ValueError):
        find_boundary(4, lambda i, n: Point(i, "pass", n), runs=10, max_runs=5)
