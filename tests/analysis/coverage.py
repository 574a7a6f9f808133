"""The coverage check of importance-sampling intervals (``test_rare.py``,
``test_rare_execution.py``): replicates of the final stage's biased runs under the
cross-entropy tilt, each replicate's interval against the exact value."""

from __future__ import annotations

import concurrent.futures as cf
import math
from dataclasses import dataclass

import numpy as np

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.rare import DEFENSIVE, FINAL_STAGE, cross_entropy, weighted_interval
from aebcheck.model.types import Model
from aebcheck.sim.rare import simulate_tilted, stage_seed

REPLICATES, RUNS, CONFIDENCE = 100, 200, 0.95


def _binomial_cdf(k: int, n: int, p: float) -> float:
    return sum(math.comb(n, j) * p**j * (1 - p) ** (n - j) for j in range(k + 1))


@dataclass(frozen=True)
class Coverage:
    """``covered`` of :data:`REPLICATES` intervals contain ``exact``; ``relative``: the mean
    relative error of a replicate's estimate; ``y``: the weighted indicators (replicates x
    runs); ``ess``: the least effective sample size of a replicate; ``stages``: of the
    cross-entropy method."""

    exact: float
    covered: int
    relative: float
    y: np.ndarray
    ess: float
    stages: int

    @property
    def tolerated(self) -> bool:
        """The count of covering intervals is Binomial(100, 0.95) for an exact interval: its
        lower-tail probability must be at least 0.001 (87 or more)."""
        return _binomial_cdf(self.covered, REPLICATES, CONFIDENCE) >= 1e-3

    @property
    def unbiased(self) -> bool:
        """The mean of all weighted runs within 4 standard errors of the exact value."""
        return bool(abs(self.y.mean() - self.exact) < 4 * self.y.std() / math.sqrt(self.y.size))


def coverage(model: Model, rid: str, exact: float, pool: cf.Executor, seed: int = 11) -> Coverage:
    """The coverage of ``rid``'s intervals: the tilt of one cross-entropy run (500 pilot runs
    per stage), then :data:`REPLICATES` replicates of :data:`RUNS` biased runs (runs
    ``RUNS r .. RUNS r + RUNS - 1`` of the final stage: disjoint Philox counters), drawn from
    the defensive mixture as ``run --rare`` draws them (:data:`DEFENSIVE`)."""
    found = cross_entropy(model, rid, seed, pilot=500, executor=pool)
    assert found is not None
    tilt, stages = found
    final = stage_seed(seed, FINAL_STAGE)
    wb = simulate_tilted(model, REPLICATES * RUNS, final, tilt, executor=pool, alpha=DEFENSIVE)
    violated = evaluate_model(model, wb.batch)[rid].violated
    y = np.where(violated, wb.weights(), 0.0).reshape(REPLICATES, RUNS)
    rows = [weighted_interval(row, CONFIDENCE) for row in y]
    covered = sum(lo <= exact <= hi for _, (lo, hi), _ in rows)
    relative = float(np.mean(np.abs(np.array([est for est, _, _ in rows]) - exact)) / exact)
    return Coverage(exact, covered, relative, y, min(ess for _, _, ess in rows), stages)
