"""The exact analysis of a plugin range source: the test plugin's table camera
(kinks at every table distance) against the simulation of the same model."""

from __future__ import annotations

import math

import numpy as np

from aebcheck.analysis.analytic import exact
from aebcheck.model import load_model
from aebcheck.sim import simulate


def test_exact_acquisition_probability_of_the_table_matches_the_simulation(camera_model):
    model = load_model(camera_model())
    ref = exact.reference_chain(model)
    assert ref.profile.max_range == 160.0 and ref.profile.certain_range == 120.0
    n = 6000
    batch = simulate(model, n, 11, jobs=1)
    acquired = (batch.time("acquired") - batch.time("in_range")) / 1e9
    warned = (batch.time("warned") - batch.time("in_range")) / 1e9
    for deadline in (0.1, 0.45, 0.9):
        p = exact.acquisition_late(ref, deadline)
        mc = float(np.mean(acquired > deadline))
        assert p.error_bound < 1e-6
        assert abs(p.value - mc) <= 5 * math.sqrt(max(p.value * (1 - p.value), 1e-4) / n), (deadline, p.value, mc)
    p, mc = exact.warning_late(ref, 0.8).value, float(np.mean(warned > 0.8))
    assert 0.01 < p < 0.05 and abs(p - mc) <= 5 * math.sqrt(p * (1 - p) / n)
    best, worst = exact.acquisition_bounds(ref)
    assert best == 0.0 and worst == 40 / 30 + 0.1  # certain at 120 m, 1.33 s after t0, plus one period
