"""The test matrix: a verdict per test case and per (case, requirement).

Each case (``test_cases:`` of the model, :class:`aebcheck.model.types.TestCase`) is the
model on the case's scenario (:func:`aebcheck.model.types.case_model`), simulated with the
same runs and seed; its requirements are evaluated and decided as the model's own are
(:mod:`aebcheck.analysis.verdicts`), and each of them that does not pass gets the case's
counterexample (:mod:`aebcheck.analysis.counterexample`). ``sweep`` and ``optimize`` judge
every point's cases with :func:`judge_case` too (``aebcheck.levers.sweep``). Semantics:
``docs/results-format.md``, "Test matrix".
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from aebcheck.analysis.counterexample import counterexample
from aebcheck.analysis.evaluate import evaluate_model, formal
from aebcheck.analysis.results import CaseResult, CaseVerdict, Results
from aebcheck.analysis.stats import Verdict
from aebcheck.analysis.verdicts import combine, decide
from aebcheck.model.types import Choice, FixedValue, Model, Normal, Scenario, TestCase, Uniform, case_model
from aebcheck.sim.trace import Batch


def judge_cases(
    model: Model, batches: Callable[[Model, TestCase], Batch], seed: int | None = None
) -> tuple[CaseResult, ...]:
    """Every case of the model's test matrix judged on ``batches(case_model, case)``, the
    runs of the model on the case's scenario (the caller's runs, seed and workers); with
    ``seed`` (the runs' seed) each case gets its counterexamples (:func:`judge_case`)."""
    out = []
    for case in model.test_cases:
        variant = case_model(model, case)
        out.append(judge_case(variant, case, batches(variant, case), seed))
    return tuple(out)


def with_cases(results: Results, cases: tuple[CaseResult, ...]) -> Results:
    """``results`` with the test matrix, and each paragraph a case serves rolled up over
    the ECREQs beneath it and those cases: it does not comply when one of them fails,
    complies when all pass (``verdicts.combine``, a case counting as its verdict)."""
    deciding = {r.id: r.verdict for r in results.requirements}
    paragraphs = []
    for p in results.paragraphs:
        serving = tuple(c for c in cases if p.id in c.paragraphs)
        if serving:
            verdict = combine([deciding[rid] for rid in p.requirements] + [c.verdict for c in serving])
            p = dataclasses.replace(p, verdict=verdict, test_cases=tuple(c.id for c in serving))
        paragraphs.append(p)
    return dataclasses.replace(results, test_cases=cases, paragraphs=tuple(paragraphs))


def case_verdict(verdicts: list[Verdict]) -> Verdict:
    """``fail`` if one fails, else ``inconclusive`` if one is, else ``pass``."""
    if "fail" in verdicts:
        return "fail"
    return "inconclusive" if "inconclusive" in verdicts else "pass"


def judge_case(model: Model, case: TestCase, batch: Batch, seed: int | None = None) -> CaseResult:
    """The case's verdicts from ``batch``, the runs of ``model`` (``case_model(..., case)``).

    With ``seed``, the seed ``batch`` was simulated with, each requirement of the case that
    does not pass and has a violation gets its counterexample: the run of the case that
    violates it by the widest margin, replayed (:func:`~aebcheck.analysis.counterexample.
    counterexample`, the rule of the model's own counterexamples; ``docs/statistics.md``,
    "Counterexample"). Without ``seed`` (a sweep's points) none is replayed."""
    evaluations = evaluate_model(model, batch)
    cells = []
    for rid in case.requirements:
        req = model.requirement(rid)
        assert req.constraint is not None  # validation: a case is judged by constrained ECREQs
        d = decide(evaluations[rid], req.acceptance)
        cells.append(CaseVerdict(**vars(d), requirement=rid, formal=formal(req.constraint)))
    examples = (
        ()
        if seed is None
        else tuple(
            cx
            for cx in (
                counterexample(model, batch, c.requirement, evaluations[c.requirement], seed)
                for c in cells
                if c.verdict != "pass"
            )
            if cx is not None
        )
    )
    return CaseResult(
        case.id,
        case.title,
        case.paragraphs,
        describe(case.scenario)
        + (
            ""
            if case.vehicle is None
            else f"; braking {case.vehicle.braking.a_const:g} m/s^2 after "
            f"{case.vehicle.braking.t_response_ns / 1e9:g} s"
        ),
        case_verdict([c.verdict for c in cells]),
        tuple(cells),
        examples,
    )


def _kmh(v: float) -> str:
    return f"{v * 3.6:.4g} km/h"


def describe(sc: Scenario) -> str:
    """The scenario in one line, speeds in km/h: ``ego 40 km/h; object moving at 20 km/h``."""
    sp = sc.ego_speed
    if isinstance(sp, FixedValue):
        ego = _kmh(sp.value)
    elif isinstance(sp, Uniform):
        ego = f"uniform {_kmh(sp.min)} .. {_kmh(sp.max)}"
    elif isinstance(sp, Normal):
        ego = f"normal {_kmh(sp.mean)} (sd {_kmh(sp.sd)})"
    else:
        assert isinstance(sp, Choice)
        ego = "one of " + ", ".join(_kmh(v) for v in sp.values)
    if sc.object_kind == "stationary":
        obj = "stationary object"
    elif sc.object_kind == "moving":
        obj = f"object moving at {_kmh(sc.target_speed)}"
    else:
        obj = f"lead at {_kmh(sc.target_speed)}, {sc.headway:g} m ahead, braking at {sc.target_decel:g} m/s^2"
    return f"ego {ego}; {obj}"
