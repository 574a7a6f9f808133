"""Parameter sweeps: every configuration of a grid of levers, each a Monte Carlo batch.

Each configuration is the model loaded with the levers' values as overrides
(exactly like ``--set``), simulated with the *same* seed, so run ``i`` of every
configuration draws the same random numbers (common random numbers, see
``docs/levers.md``), and judged requirement by requirement with the analysis'
own statistics (:func:`aebcheck.analysis.verdicts.decide`).

A configuration's overall verdict is decided by its ECREQs and, for a model with a test
matrix (``test_cases:``), its test cases, as the exit code of ``aebcheck run`` is: ``pass``
when every ECREQ and every case passes, ``fail`` when one fails, ``inconclusive``
otherwise. Each case is simulated as ``run`` simulates it: its own Monte Carlo of the
configuration's model on the case's scenario, with the same runs and seed
(:func:`members`), judged by :func:`aebcheck.analysis.matrix.judge_case`. Budgets are
reported per configuration but, being white-box diagnostics, do not decide.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import dataclasses
from collections.abc import Callable, Generator, Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.matrix import judge_case
from aebcheck.analysis.stats import Verdict
from aebcheck.analysis.verdicts import Decision, combine, decide, decides
from aebcheck.errors import Interruption
from aebcheck.levers.executors import local_executor
from aebcheck.levers.grid import Configuration, Lever, grid
from aebcheck.model import load_model
from aebcheck.model.types import Model, UnknownId, case_model
from aebcheck.sim import Interrupted, interrupt, simulate
from aebcheck.sim.montecarlo import PendingBatch, shutdown_pool, submit_batch
from aebcheck.sim.trace import Batch


class RunAccountingError(RuntimeError):
    """A batch that lost or duplicated runs (an executor bug; never silently accepted).

    Not an :class:`~aebcheck.errors.AebcheckError`: a defect, which the command line
    reports as an internal error with its traceback (exit 70)."""


@dataclass(frozen=True)
class Outcome:
    """One constrained requirement at one configuration; ``method``: what decided it,
    ``mc`` (the Monte Carlo's ``decision``) or ``exact`` (``decision`` then holds the exact
    probability as its rate and the value +- its error bound as its interval, no runs)."""

    id: str
    level: str
    decision: Decision
    method: str = "mc"


@dataclass(frozen=True)
class CaseOutcome:
    """One test case at one configuration: its verdict (``fail`` if one of its
    requirements fails, else ``inconclusive`` if one is, else ``pass``, as in ``run``)
    and an outcome per requirement that judges it (the case's order)."""

    id: str
    verdict: Verdict
    outcomes: tuple[Outcome, ...]


@dataclass(frozen=True)
class ConfigurationResult:
    """The evidence at one configuration: ``model_sha256`` of the model with the
    overrides applied, ``runs`` simulated, an outcome per constrained requirement
    (model order), a :class:`CaseOutcome` per test case (none for a model without a
    test matrix) and the overall ``verdict`` of its ECREQs and cases."""

    configuration: Configuration
    model_sha256: str
    runs: int
    outcomes: tuple[Outcome, ...]
    cases: tuple[CaseOutcome, ...] = ()

    @property
    def verdict(self) -> Verdict:
        ecreqs = [o.decision.verdict for o in self.outcomes if decides(o.level)]
        return overall(ecreqs + [c.verdict for c in self.cases])

    @property
    def failing_cases(self) -> tuple[str, ...]:
        """The ids of the test cases that do not pass (fail or inconclusive), in model order."""
        return tuple(c.id for c in self.cases if c.verdict != "pass")

    def outcome(self, rid: str) -> Outcome:
        """The outcome of requirement ``rid``; :class:`UnknownId` if it has none."""
        for o in self.outcomes:
            if o.id == rid:
                return o
        raise UnknownId.among("constrained requirement", rid, (o.id for o in self.outcomes))


@dataclass(frozen=True)
class RequirementInfo:
    """What a sweep report shows about a requirement, from the base model."""

    id: str
    level: str
    title: str
    max_violation_rate: float
    confidence: float


@dataclass(frozen=True)
class CaseInfo:
    """What a sweep report shows about a test case, from the base model."""

    id: str
    title: str
    paragraphs: tuple[str, ...]
    requirements: tuple[str, ...]


@dataclass(frozen=True)
class Sweep:
    """A finished sweep: the base model, the levers, and a result per configuration
    in grid order (first lever slowest)."""

    model_path: str
    model_sha256: str
    model_name: str
    seed: int
    runs: int
    levers: tuple[Lever, ...]
    requirements: tuple[RequirementInfo, ...]
    results: tuple[ConfigurationResult, ...]
    test_cases: tuple[CaseInfo, ...] = ()

    @property
    def verdicts(self) -> tuple[Verdict, ...]:
        return tuple(r.verdict for r in self.results)


#: a configuration's verdict is the analysis' roll-up (:func:`combine`), named as a verdict
_AS_VERDICT: dict[str, Verdict] = {"complies": "pass", "does-not-comply": "fail", "not-demonstrated": "inconclusive"}


def overall(verdicts: list[Verdict]) -> Verdict:
    """``pass`` if all pass (and there is at least one), ``fail`` if any fails."""
    return _AS_VERDICT[combine(verdicts)]


def check_runs(batch: Batch, runs: int) -> None:
    """Every run index ``0..runs-1`` exactly once, in order (a retried chunk that
    came back twice, or a lost one, would break this)."""
    if batch.runs != runs or not np.array_equal(batch.run_index, np.arange(runs, dtype=np.int64)):
        seen = np.unique(batch.run_index).size
        raise RunAccountingError(
            f"expected runs 0..{runs - 1} once each, got {batch.runs} rows with {seen} distinct run indices"
        )


def judge(model: Model, batch: Batch) -> tuple[Outcome, ...]:
    """Decide every constrained requirement of ``model`` on ``batch``."""
    evaluations = evaluate_model(model, batch)
    return tuple(Outcome(r.id, r.level, decide(evaluations[r.id], r.acceptance)) for r in model.constrained)


def members(model: Model) -> tuple[Model, ...]:
    """What one configuration simulates: ``model`` itself, then the model on each test
    case's scenario (:func:`~aebcheck.model.types.case_model`), as ``aebcheck run`` does."""
    return (model, *(case_model(model, case) for case in model.test_cases))


def judge_cases(model: Model, batches: tuple[Batch, ...]) -> tuple[CaseOutcome, ...]:
    """Each test case of ``model`` judged on its batch (``batches[k]``: the runs of
    ``members(model)[k + 1]``), by :func:`aebcheck.analysis.matrix.judge_case`."""
    out = []
    for case, variant, batch in zip(model.test_cases, members(model)[1:], batches, strict=True):
        judged = judge_case(variant, case, batch)
        outcomes = tuple(
            Outcome(cell.requirement, model.requirement(cell.requirement).level, plain_decision(cell))
            for cell in judged.requirements
        )
        out.append(CaseOutcome(case.id, judged.verdict, outcomes))
    return tuple(out)


def plain_decision(d: Decision) -> Decision:
    """``d`` as a plain :class:`Decision` (a test-matrix cell carries more fields)."""
    return Decision(*(getattr(d, f.name) for f in dataclasses.fields(Decision)))


def judge_configuration(
    model: Model, configuration: Configuration, batch: Batch, runs: int, case_batches: tuple[Batch, ...] = ()
) -> ConfigurationResult:
    """Judge ``batch``, which must hold runs ``0 .. runs - 1`` of ``model``, and each test
    case on its batch of ``case_batches`` (the same runs of the case's model)."""
    check_runs(batch, runs)
    for b in case_batches:
        check_runs(b, runs)
    cases = judge_cases(model, case_batches) if model.test_cases else ()
    return ConfigurationResult(configuration, model.sha256, runs, judge(model, batch), cases)


def extend_runs(
    model: Model,
    batch: Batch | None,
    runs: int,
    seed: int,
    *,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
) -> Batch:
    """Runs ``0 .. runs - 1`` of ``model``, reusing ``batch`` (runs ``0 .. m - 1`` of the
    same model and seed, or None): only runs ``m .. runs - 1`` are simulated. Run
    ``i`` depends only on ``(seed, i)``, so the result equals simulating from scratch."""
    have = 0 if batch is None else batch.runs
    if batch is not None and have >= runs:
        return (
            batch
            if have == runs
            else Batch(
                batch.step_ids,
                batch.run_index[:runs],
                batch.v0[:runs],
                batch.times[:runs],
                batch.speed[:runs],
                batch.gap[:runs],
                batch.events[:runs],
            )
        )
    new = simulate(model, runs - have, seed, start=have, executor=executor, jobs=jobs, chunk_size=chunk_size)
    return new if batch is None else Batch.concat([batch, new])


class SweepInterrupted(Interruption):
    """Ctrl-C during a sweep: ``completed`` holds the configurations that finished."""

    def __init__(self, completed: tuple[ConfigurationResult, ...]):
        super().__init__(f"interrupted after {len(completed)} configurations")
        self.completed = completed


@dataclass(frozen=True)
class SweepPlan:
    """A loaded grid: the base model and every configuration's model, ready to simulate."""

    path: str
    base: Model
    levers: tuple[Lever, ...]
    configurations: tuple[Configuration, ...]
    models: tuple[Model, ...]


def prepare_sweep(
    path: str, levers: tuple[Lever, ...] | list[Lever], base_overrides: Mapping[str, str] | None = None
) -> SweepPlan:
    """Expand the grid and load every configuration before simulating any, so that
    a bad value fails at once (``LeverError``, ``ModelError``), not after hours."""
    levers = tuple(levers)
    configurations = grid(levers)
    base_overrides = dict(base_overrides or {})
    base = load_model(path, overrides=base_overrides)
    models = tuple(load_model(path, overrides={**base_overrides, **c.overrides}) for c in configurations)
    return SweepPlan(str(path), base, levers, configurations, models)


def execute_sweep(
    plan: SweepPlan,
    *,
    runs: int | None = None,
    seed: int | None = None,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    on_result: Callable[[ConfigurationResult, int], None] | None = None,
) -> Sweep:
    """Simulate and judge every configuration of ``plan`` with one seed (common
    random numbers). ``runs``/``seed`` default to the base model's ``simulation``;
    one ``executor`` serves every configuration (None: a local pool of ``jobs``
    workers for the sweep, or inline when ``jobs == 1``); ``on_result(result, total)``
    is called after each, in grid order. Ctrl-C raises :class:`SweepInterrupted`.

    With an executor the next configuration's first chunks (a window, see
    :func:`~aebcheck.sim.montecarlo.submit_batch`) are queued before this one is
    collected and judged, so the workers never wait for the judging nor for the
    last chunks of a configuration; configurations are collected in order."""
    runs = plan.base.simulation.runs if runs is None else runs
    seed = plan.base.simulation.seed if seed is None else seed
    results: list[ConfigurationResult] = []
    own = local_executor(jobs) if executor is None and jobs != 1 else None
    pool = own if own is not None else executor
    # every configuration's model, then its test cases' (one flat queue keeps the workers busy;
    # built lazily, so a large grid holds no case models beyond the one queued ahead)
    simulated = (m for model in plan.models for m in members(model))
    try:
        with (
            interrupt.deferred_sigint(),
            contextlib.closing(_batches(simulated, runs, seed, pool, jobs, chunk_size)) as batches,
        ):
            # a Ctrl-C between configurations stops at the next checkpoint
            for configuration, model in zip(plan.configurations, plan.models, strict=True):
                batch = next(batches)
                cases = tuple(next(batches) for _ in model.test_cases)
                results.append(judge_configuration(model, configuration, batch, runs, cases))
                if on_result is not None:
                    on_result(results[-1], len(plan.configurations))
                interrupt.checkpoint()
    except (Interrupted, KeyboardInterrupt):
        raise SweepInterrupted(tuple(results)) from None
    finally:
        if own is not None:  # outside the deferred block: a Ctrl-C now must not turn results into a traceback
            shutdown_pool(own)
    return make_sweep(plan, runs, seed, tuple(results))


def _batches(
    models: Iterable[Model], runs: int, seed: int, pool: cf.Executor | None, jobs: int | None, chunk_size: int | None
) -> Generator[Batch, None, None]:
    """Each model's batch, in order (``models`` is read lazily, one ahead). With a pool the
    next model's first chunks are queued before this one's are collected; closing the
    generator cancels them."""
    if pool is None:
        for model in models:
            yield simulate(model, runs, seed, jobs=1, chunk_size=chunk_size)
        return
    queue = iter(models)
    following = next(queue, None)
    ahead: PendingBatch | None = None
    try:
        while following is not None:
            current = ahead or submit_batch(following, runs, seed, pool, jobs=jobs, chunk_size=chunk_size)
            following = next(queue, None)
            ahead = (
                None
                if following is None
                else submit_batch(following, runs, seed, pool, jobs=jobs, chunk_size=chunk_size)
            )
            yield current.collect()
    finally:
        if ahead is not None:
            ahead.cancel()


def make_sweep(plan: SweepPlan, runs: int, seed: int, results: tuple[ConfigurationResult, ...]) -> Sweep:
    """A :class:`Sweep` of (possibly partial) ``results``."""
    base = plan.base
    infos = tuple(
        RequirementInfo(r.id, r.level, r.title, r.acceptance.max_violation_rate, r.acceptance.confidence)
        for r in base.constrained
    )
    cases = tuple(CaseInfo(c.id, c.title, c.paragraphs, c.requirements) for c in base.test_cases)
    return Sweep(plan.path, base.sha256, base.name, seed, runs, plan.levers, infos, results, cases)


def run_sweep(
    path: str,
    levers: tuple[Lever, ...] | list[Lever],
    *,
    runs: int | None = None,
    seed: int | None = None,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    base_overrides: Mapping[str, str] | None = None,
    on_result: Callable[[ConfigurationResult, int], None] | None = None,
) -> Sweep:
    """:func:`prepare_sweep` then :func:`execute_sweep`."""
    return execute_sweep(
        prepare_sweep(path, levers, base_overrides),
        runs=runs,
        seed=seed,
        executor=executor,
        jobs=jobs,
        chunk_size=chunk_size,
        on_result=on_result,
    )
