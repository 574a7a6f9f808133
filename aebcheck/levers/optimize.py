"""Optimisation of one lever: the smallest (or largest) value for which every ECREQ passes
(and, for a model with a test matrix, every test case: each case's own Monte Carlo, as in
``aebcheck run`` and ``sweep``).

The candidates are the lever's range ``LO..HI`` at the tolerance step (exact
rational values, HI always included); :func:`aebcheck.levers.search.find_boundary`
bisects them, assuming the lever is monotone, and checks that assumption on
the points it evaluated. Every evaluation simulates the model with the lever
set to the candidate and the same seed (common random numbers), so adding
runs at a point extends the same runs ``0..n-1`` (of the model and of each test case's
model): only the new runs are simulated.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Literal

from aebcheck.analysis.methods import exact_decision, interval_verdict
from aebcheck.analysis.verdicts import Decision, decides
from aebcheck.levers.grid import Configuration, LeverError, Value, format_value, parse_range, parse_value
from aebcheck.levers.search import Boundary, Point, find_boundary, next_runs
from aebcheck.levers.sweep import ConfigurationResult, Outcome, extend_runs, judge_configuration, members
from aebcheck.model import load_model
from aebcheck.model.types import Model
from aebcheck.model.units import unit_of
from aebcheck.sim import interrupt
from aebcheck.sim.trace import Batch

#: candidate steps when no tolerance is given: (HI - LO) / 2^6, so ~6 bisections
DEFAULT_DIVISIONS = 64


@dataclass(frozen=True)
class Optimum:
    """The outcome of an optimisation.

    ``boundary`` holds indices into ``candidates``; ``evidence`` the latest
    result per evaluated candidate index. ``found`` is the extreme candidate
    that passes (None if none does); when ``boundary.narrowed`` is False the
    true boundary lies between ``last_fail`` (exclusive) and ``found``.
    """

    model_path: str
    model_sha256: str
    path: str
    goal: Literal["min", "max"]
    candidates: tuple[Value, ...]
    seed: int
    runs: int
    max_runs: int
    boundary: Boundary
    evidence: Mapping[int, ConfigurationResult]
    test_cases: tuple[str, ...] = ()  #: the ids of the model's test cases (they decide too)

    @property
    def criterion(self) -> str:
        """What a passing value satisfies: ``every ECREQ`` (and every test case)."""
        return "every ECREQ and every test case" if self.test_cases else "every ECREQ"

    def value(self, index: int | None) -> Value | None:
        return None if index is None else self.candidates[index]

    @property
    def found(self) -> Value | None:
        return self.value(self.boundary.found)

    @property
    def neighbour(self) -> Value | None:
        return self.value(self.boundary.neighbour)

    @property
    def last_fail(self) -> Value | None:
        return self.value(self.boundary.last_fail)

    @property
    def evaluations(self) -> int:
        return len(self.boundary.points)

    @property
    def total_runs(self) -> int:
        """Runs simulated: each point's runs, for the model and for each of its test cases."""
        return sum(p.runs for p in self.boundary.points) * (1 + len(self.test_cases))

    def statement(self) -> str:
        """One sentence for the terminal and the report."""
        extreme = "smallest" if self.goal == "min" else "largest"
        every = self.criterion
        lo, hi = self.candidates[0].text, self.candidates[-1].text
        if self.found is None:
            if self.boundary.narrowed:
                return f"no value of {self.path} in {lo}..{hi} passes {every}"
            end = hi if self.goal == "min" else lo
            return (
                f"no value of {self.path} in {lo}..{hi} is proven to pass {every}: at {end} the "
                f"verdict is still inconclusive after --max-runs {self.max_runs}"
            )
        if self.boundary.found == (0 if self.goal == "min" else len(self.candidates) - 1):
            end = "lower" if self.goal == "min" else "upper"
            return (
                f"{every} already passes at the {end} end of the range, {self.found.text}: "
                f"the boundary lies beyond it; widen --range"
            )
        neighbour = self.neighbour  # not at the end of the range (above): there is one
        if self.boundary.narrowed and neighbour is not None:
            return (
                f"{extreme} value of {self.path} for which {every} passes: {self.found.text} "
                f"(it fails at {neighbour.text}); it lies between {lo} and {hi}"
            )
        if self.last_fail is not None:
            other = f"{self.last_fail.text} (fails)"
        else:
            other = f"{lo if self.goal == 'min' else hi} (inconclusive)"
        ends = (other, f"{self.found.text} (passes)")
        a, b = ends if self.goal == "min" else ends[::-1]
        return (
            f"the boundary of {self.path} could not be narrowed within --max-runs {self.max_runs}: "
            f"it lies between {a} and {b}; {self.found.text} is the {extreme} value proven to pass"
        )


def candidates(range_text: str, tolerance: str | None = None) -> tuple[Value, ...]:
    """``LO..HI`` (or ``LO..HI:STEP``) with the step ``tolerance`` -> ascending
    candidate values, HI always included. Default step: (HI - LO) / 64."""
    if range_text.count("..") != 1:
        raise LeverError(f"cannot read --range {range_text!r}: write LO..HI, e.g. 10Hz..20Hz")
    bounds, _, step_text = range_text.partition(":")
    if step_text and tolerance:
        raise LeverError("give the step either in --range LO..HI:STEP or as --tolerance, not both")
    lo_text, hi_text = bounds.split("..")
    lo, hi = parse_value(lo_text), parse_value(hi_text)
    if lo.si is None or hi.si is None or lo.dimension != hi.dimension:
        raise LeverError(f"--range {range_text!r}: LO and HI must be numbers of one dimension")
    if hi.si <= lo.si:
        raise LeverError(f"--range {range_text!r}: HI must be greater than LO")
    step = step_text or tolerance
    if step:
        values = parse_range(f"{lo_text}..{hi_text}:{step}")  # refuses a zero or negative step
    else:
        units = [unit_of(lo.text), unit_of(hi.text)]
        width = (hi.si - lo.si) / DEFAULT_DIVISIONS
        values = tuple(
            Value(format_value(lo.si + k * width, units), lo.si + k * width, lo.dimension)
            for k in range(DEFAULT_DIVISIONS + 1)
        )
    if values[-1].si != hi.si:
        values = (*values, Value(hi.text, hi.si, hi.dimension))
    return values


def _runs_to_decide(result: ConfigurationResult) -> int | None:
    """The largest number of runs an inconclusive ECREQ (of the model or of a test case)
    asks for (None if none knows)."""
    wanted = [
        o.decision.runs_to_decide
        for o in (*result.outcomes, *(o for c in result.cases for o in c.outcomes))
        if decides(o.level) and o.decision.verdict == "inconclusive" and o.decision.runs_to_decide is not None
    ]
    return max(wanted) if wanted else None


def exact_outcomes(model: Model) -> tuple[tuple[Outcome, ...], tuple[str, ...]]:
    """The ECREQs of ``model`` that have an exact probability, each decided by it (the
    value +- its error bound; ``runs`` 0), and the ids of those that have none."""
    from aebcheck.analysis.analytic import evaluate_analytically

    ecreqs = [r for r in model.constrained if decides(r.level)]
    report = evaluate_analytically(model, only={r.id for r in ecreqs})
    probability = {c.requirement: c.probability for c in report.constraints if c.probability is not None}
    outcomes, others = [], []
    for r in ecreqs:
        p = probability.get(r.id)
        if p is None:
            others.append(r.id)
            continue
        interval = exact_decision(p.value, p.error_bound, "inconclusive").interval
        a = r.acceptance
        verdict = interval_verdict(interval, a.max_violation_rate)
        decision = Decision(verdict, 0, 0, 0, p.value, interval, a.confidence, a.max_violation_rate, None)
        outcomes.append(Outcome(r.id, r.level, decision, "exact"))
    return tuple(outcomes), tuple(others)


def optimize(
    path: str,
    lever_path: str,
    values: tuple[Value, ...],
    *,
    goal: Literal["min", "max"] = "min",
    runs: int,
    max_runs: int,
    seed: int | None = None,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    base_overrides: Mapping[str, str] | None = None,
    on_point: Callable[[Value, ConfigurationResult], None] | None = None,
    method: Literal["exact", "mc"] = "mc",
) -> Optimum:
    """Find the extreme value of ``lever_path`` among ``values`` (ascending) for
    which every ECREQ of the model at ``path`` passes.

    ``method`` ``exact``: the ECREQs with an exact probability are decided by it (the
    value +- its error bound, no simulation) during the bisection; the others, if any,
    by the Monte Carlo at the found value only, since a candidate that fails an exact
    ECREQ fails whatever the others say. Should they not pass there, the search is
    repeated with the Monte Carlo (docs/levers.md). Test cases are always decided by
    their Monte Carlo, so with ``exact`` they are judged with the others at the found value."""
    numbers = [v.si for v in values]
    if any(x is None for x in numbers):
        raise LeverError("candidate values must be numbers with a unit")
    if any(b <= a for a, b in itertools.pairwise(x for x in numbers if x is not None)):
        raise LeverError("candidate values must be strictly ascending")
    base_overrides = dict(base_overrides or {})
    base = load_model(path, overrides=base_overrides)
    seed = base.simulation.seed if seed is None else seed
    models: dict[int, Model] = {}
    evidence: dict[int, ConfigurationResult] = {}
    batches: dict[int, tuple[Batch, ...]] = {}  # per candidate: the runs 0..m-1 simulated so far, per member

    exact: dict[int, tuple[tuple[Outcome, ...], tuple[str, ...]]] = {}  # per candidate: exact outcomes, the rest

    def model_at(index: int) -> tuple[Configuration, Model]:
        configuration = Configuration(index, ((lever_path, values[index]),))
        if index not in models:
            models[index] = load_model(path, overrides={**base_overrides, **configuration.overrides})
        return configuration, models[index]

    def evaluate_exact(index: int, n: int) -> Point:
        """The exact ECREQs alone; the Monte Carlo where there is none or it cannot decide."""
        interrupt.checkpoint()
        configuration, model = model_at(index)
        if index not in exact:
            exact[index] = exact_outcomes(model)
        outcomes, _ = exact[index]
        result = ConfigurationResult(configuration, model.sha256, 0, outcomes)
        if not outcomes or result.verdict == "inconclusive":  # none, or one within its error bound of the limit
            return evaluate(index, n)
        evidence[index] = result
        if on_point is not None:
            on_point(values[index], result)
        return Point(index, result.verdict, 0, None, result)

    def evaluate(index: int, n: int) -> Point:
        interrupt.checkpoint()
        configuration, model = model_at(index)
        have = batches.get(index) or (None,) * (1 + len(model.test_cases))
        batch, *cases = batches[index] = tuple(
            extend_runs(m, b, n, seed, executor=executor, jobs=jobs, chunk_size=chunk_size)
            for m, b in zip(members(model), have, strict=True)
        )
        result = judge_configuration(model, configuration, batch, n, tuple(cases))
        if index in exact:  # the exact ECREQs that decide keep their exact decision beside the simulated rest
            by_id = {o.id: o for o in exact[index][0] if o.decision.verdict != "inconclusive"}
            result = dataclasses.replace(result, outcomes=tuple(by_id.get(o.id, o) for o in result.outcomes))
        evidence[index] = result
        if on_point is not None:
            on_point(values[index], result)
        return Point(index, result.verdict, n, _runs_to_decide(result), result)

    with interrupt.deferred_sigint():  # Ctrl-C stops at the next evaluation or chunk (KeyboardInterrupt, Interrupted)
        if method == "exact":
            boundary = find_boundary(len(values), evaluate_exact, goal=goal, runs=runs, max_runs=max_runs)
            found = boundary.found
            if found is not None and found in exact and (exact[found][1] or base.test_cases):
                confirm = [evaluate(found, runs)]  # the ECREQs without an exact value, at the found value
                while (more := next_runs(confirm[-1], max_runs)) is not None:
                    confirm.append(evaluate(found, more))
                boundary = dataclasses.replace(boundary, points=boundary.points + tuple(confirm))
                if confirm[-1].verdict != "pass":  # they fail or stay open there: search with the Monte Carlo
                    exact.clear()
                    boundary = find_boundary(len(values), evaluate, goal=goal, runs=runs, max_runs=max_runs)
        else:
            boundary = find_boundary(len(values), evaluate, goal=goal, runs=runs, max_runs=max_runs)
    cases = tuple(c.id for c in base.test_cases)
    return Optimum(path, base.sha256, lever_path, goal, tuple(values), seed, runs, max_runs, boundary, evidence, cases)
