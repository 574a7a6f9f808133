"""A synthetic Monte Carlo batch for the report tests: the case study's steps
with plausible random times, evaluated by the real analysis into Results.

It is not a simulation (no engine, no physics): it only has to give every
constraint a distribution, with violations on ECREQ-2 that go with ACQ-BUDGET
violations, so the dossier has a failing requirement with a root cause.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import yaml

from aebcheck.analysis.assemble import analytic_data, judge
from aebcheck.model.build import build_model
from aebcheck.sim.trace import Batch

ROOT = Path(__file__).resolve().parents[2]
MS = 1_000_000


def baseline_document() -> dict:
    return yaml.safe_load((ROOT / "models" / "aeb_highway_baseline.yaml").read_text())


def synthetic_batch(model, runs: int, seed: int) -> Batch:
    rng = np.random.default_rng(seed)
    t_in = np.full(runs, 1000 * MS, dtype=np.int64)
    # acquisition: a 10 Hz sample grid with a random phase, each sample detecting with p = 0.55
    acq = t_in + rng.integers(0, 100 * MS, runs) + 100 * MS * rng.geometric(0.55, runs).astype(np.int64) - 100 * MS
    det = acq + 10 * MS
    tracking = det + rng.integers(0, 40 * MS, runs)
    predicted = tracking + 30 * MS
    warned = predicted + 10 * MS
    onset = t_in + 1400 * MS + rng.integers(0, 60 * MS, runs)
    assessing = onset - 15 * MS
    requested = assessing + 10 * MS
    full = onset + 600 * MS
    still = full + 7100 * MS
    wb = {
        "in_range": t_in,
        "acquired": acq,
        "detected": det,
        "tracking": tracking,
        "predicted": predicted,
        "warned": warned,
        "assessing": assessing,
        "brake_requested": requested,
        "brake_onset": onset,
        "full_deceleration": full,
        "standstill": still,
    }
    ids = tuple(s.id for s in model.steps)
    times = np.empty((runs, len(ids)), dtype=np.int64)
    speed = np.full((runs, len(ids)), 30.0)
    gap = np.full((runs, len(ids)), 100.0)
    for j, sid in enumerate(ids):
        times[:, j] = wb[model.realization(sid)]
        if model.realization(sid) == "full_deceleration":
            speed[:, j] = 28.4
        if model.realization(sid) == "standstill":
            speed[:, j] = 0.0
            gap[:, j] = rng.uniform(0.5, 6.0, runs)
    return Batch(
        ids, np.arange(runs, dtype=np.int64), np.full(runs, 30.0), times, speed, gap, np.full(runs, 100, dtype=np.int64)
    )


def synthetic_results(
    runs: int = 2000,
    seed: int = 7,
    title: str | None = None,
    created: str = "2025-10-01T00:00:00Z",
    analytic: bool = True,
    overrides: dict | None = None,
):
    """Results of the synthetic batch; with ``analytic`` the real analytic evaluation of
    the baseline beside it (the synthetic detection rate is not the model's, so some
    exact probabilities disagree with it: the dossier must flag them)."""
    doc = baseline_document()
    if title is not None:
        doc = copy.deepcopy(doc)
        doc["title"] = title
    model = build_model(doc, source="models/aeb_highway_baseline.yaml", sha256="0" * 64)
    return judge(
        model,
        synthetic_batch(model, runs, seed),
        seed=seed,
        created=created,
        overrides=overrides,
        analytic=analytic_data(model) if analytic else None,
    )


#: a model title that tries HTML, Markdown and link injection
HOSTILE = "AEB <script>alert('x')</script> | *bold* & [link](http://evil)"


def mask_date(data: bytes) -> bytes:
    """``data`` with the dossier's date (ISO 8601, with or without Z) and the
    SOURCE_DATE_EPOCH that pins it replaced: what may differ between two renders."""
    import re

    data = re.sub(rb"SOURCE_DATE_EPOCH=\d+", b"SOURCE_DATE_EPOCH=EPOCH", data)
    return re.sub(rb"\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z?", b"DATE", data)
