"""The test plugin's camera in the simulation: its detection rate at a fixed distance
is its table's probability (checked by hand), within a binomial interval."""

from __future__ import annotations

import numpy as np

from aebcheck.analysis.stats import clopper_pearson
from aebcheck.model import load_model
from aebcheck.sim import simulate

RUNS = 4000


def test_detection_rate_at_fixed_distances_is_the_table(camera_model):
    # 10 Hz from phase 0: t0 = 100 ms (the longest period), the first sample in range is at t0, where the
    # object is at the camera's maximum range 160 m, the next at 157 m (30 m/s x 100 ms later)
    model = load_model(camera_model(phase="0 ms"))
    batch = simulate(model, RUNS, 7, jobs=1)
    late = batch.time("acquired") - batch.time("in_range")
    first = int(np.sum(late == 0))
    second = int(np.sum(late == 100_000_000))
    # p(160 m) = 0.25, the table's last point; p(157 m) = 0.5 + (157 - 140) (0.25 - 0.5) / 20 = 0.2875
    for k, n, p in ((first, RUNS, 0.25), (second, RUNS - first, 0.2875)):
        lo, hi = clopper_pearson(k, n, 0.999)
        assert lo <= p <= hi, (k, n, p)
    # every run detects by 120 m (p = 1), 40 m = 1.33 s after t0: at the latest at the 14th sample
    assert int(late.max()) <= 1_400_000_000
