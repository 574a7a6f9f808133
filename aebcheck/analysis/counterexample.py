"""Counterexamples: the worst violating run of each requirement that does not pass.

A violation rate says how often; a counterexample shows how. For every ECREQ
whose verdict is not ``pass`` and that has a violation, the run that violates
it by the widest margin (a run in which a needed step never occurred counts as
the widest; ties go to the lowest run index) is replayed job by job
(:func:`aebcheck.sim.timeline.replay`, exact: its steps are checked against
the batch's row, and a batch that is not the seed's, such as a synthetic one,
gets no counterexample) and kept, within a window around its steps, as plain
data for the dossier's swim-lane figure.

Window: from 100 ms before the run's earliest step to 100 ms after the
earliest of three instants: the latest step the requirement's constraint
names (``t2`` for ``t2 - t1 >= 800 ms``), :data:`MAX_SPAN_NS` after the
earliest step (a standstill 7.8 s after brake onset would otherwise drown the
processing chain in brake-control jobs), and the run's last job (a run ends
once every step is known; later steps of the braking profile are closed
forms). The jobs activated inside the window are kept; steps outside it are
listed, not drawn.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from aebcheck.analysis.evaluate import Evaluation
from aebcheck.model.constraints import kind_of
from aebcheck.model.types import Model
from aebcheck.sim.timeline import replay
from aebcheck.sim.trace import NEVER, Batch

MARGIN_NS = 100_000_000  #: shown before the earliest and after the latest step
MAX_SPAN_NS = 3_000_000_000  #: longest stretch of a run drawn, from its earliest step


@dataclass(frozen=True)
class Lane:
    """One function's jobs in the window: ``(activation_ns, output_ns or None, published)``."""

    function: str
    title: str
    component: str
    jobs: tuple[tuple[int, int | None, bool], ...]


@dataclass(frozen=True)
class Counterexample:
    """Run ``run`` (of the results' seed), the worst violation of ``requirement``:
    its measured ``value`` in ``unit`` (None when a needed step never occurred or
    the detection never came), every step's instant (ns since the start of the
    run; ``NEVER`` = -1 if it did not occur), the ``window`` drawn and the lanes."""

    requirement: str
    run: int
    value: float | None
    unit: str
    steps: Mapping[str, int]
    window: tuple[int, int]
    lanes: tuple[Lane, ...]


def worst_row(ev: Evaluation) -> int | None:
    """Row of the run that violates ``ev`` by the widest margin, or None if none does."""
    if not ev.violated.any():
        return None
    # the distance beyond the limit; a run without the step or the detection is the widest
    unknown = ev.missing | ~np.isfinite(ev.values)
    values = np.where(unknown, 0.0, ev.values)
    margin = np.full(values.shape, -np.inf)
    if ev.lower is not None:
        margin = np.maximum(margin, ev.lower - values)
    if ev.upper is not None:
        margin = np.maximum(margin, values - ev.upper)
    margin = np.where(ev.violated, np.where(unknown, np.inf, margin), -np.inf)
    return int(np.argmax(margin))  # the first of equal margins: the lowest run index


def counterexample(model: Model, batch: Batch, requirement: str, ev: Evaluation, seed: int) -> Counterexample | None:
    """The worst violating run of ``requirement`` replayed, or None without violations."""
    row = worst_row(ev)
    if row is None:
        return None
    constraint = model.requirement(requirement).constraint
    run = int(batch.run_index[row])
    timeline = replay(model, run, seed)
    if [timeline.steps.get(s, NEVER) for s in batch.step_ids] != batch.times[row].tolist():
        return None  # not this seed's run (a batch that simulate did not make, e.g. a synthetic one)
    occurred = [t for t in timeline.steps.values() if t != NEVER]
    first = min(occurred) if occurred else 0
    named = [timeline.steps.get(sid, NEVER) for sid in kind_of(constraint).steps(constraint)]
    named = [t for t in named if t != NEVER] or occurred or [first]
    last = min(max(named), first + MAX_SPAN_NS)
    # the run ends once every step is known (later ones are closed forms): draw no empty stretch
    jobs_end = max((j.activation_ns for js in timeline.jobs.values() for j in js), default=last)
    start, stop = max(0, first - MARGIN_NS), min(last, jobs_end) + MARGIN_NS
    shown = timeline.window(start, stop)
    lanes = tuple(
        Lane(f.id, f.title, f.component, tuple((j.activation_ns, j.output_ns, j.published) for j in shown.jobs[f.id]))
        for f in model.functions
    )
    value = float(ev.values[row])
    return Counterexample(
        requirement,
        run,
        value if np.isfinite(value) else None,
        ev.quantity.unit,
        dict(timeline.steps),
        (start, stop),
        lanes,
    )
