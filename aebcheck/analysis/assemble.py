"""From a model and its simulated batch to :class:`Results` (no printing, no files)."""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import os
from collections.abc import Iterable, Mapping

import numpy as np

from aebcheck import __version__
from aebcheck.analysis.analytic.report import AnalyticReport
from aebcheck.analysis.analytic.resources import with_analytic
from aebcheck.analysis.counterexample import Counterexample, counterexample
from aebcheck.analysis.evaluate import Evaluation, constraint_of, evaluate_model
from aebcheck.analysis.methods import DEFAULT_METHOD, Method, MethodDecision, exact_decides, exact_decision, verdict_of
from aebcheck.analysis.resources import resource_report
from aebcheck.analysis.results import (
    FORMAT,
    ConstraintInfo,
    CrossCheck,
    Evidence,
    ModelInfo,
    ParagraphResult,
    RequirementResult,
    Results,
    ToolInfo,
    TraceResult,
)
from aebcheck.analysis.rootcause import RootCause, root_causes
from aebcheck.analysis.separation import separations
from aebcheck.analysis.stats import clopper_pearson
from aebcheck.analysis.summary import histogram, summarize
from aebcheck.analysis.verdicts import Decision, decide, decides, roll_up
from aebcheck.errors import AebcheckError
from aebcheck.model.chars import printable
from aebcheck.model.constraints import Constraint, kind_of
from aebcheck.model.frozen import thaw
from aebcheck.model.types import Model, Requirement
from aebcheck.sim.trace import NEVER, Batch


class CreatedError(AebcheckError, ValueError):
    """SOURCE_DATE_EPOCH is set but not an integer from 0 to :data:`MAX_EPOCH`."""


#: 9999-12-31T23:59:59Z, the last instant that ``created``'s four-digit year can hold
MAX_EPOCH = 253_402_300_799


def created_timestamp(environ: Mapping[str, str] | None = None) -> str:
    """ISO 8601 UTC time of the analysis: ``SOURCE_DATE_EPOCH`` (seconds since
    the epoch, the reproducible-builds convention) when set, else now."""
    env = os.environ if environ is None else environ
    raw = env.get("SOURCE_DATE_EPOCH")
    if raw is None or raw == "":
        when = _dt.datetime.now(_dt.UTC).replace(microsecond=0)
    else:
        digits = raw.strip()
        # ASCII digits only: str.isdigit() also accepts '²', which int() refuses
        if not (digits.isascii() and digits.isdigit() and len(digits) <= 12 and int(digits) <= MAX_EPOCH):
            raise CreatedError(
                f"SOURCE_DATE_EPOCH must be an integer number of seconds from 0 to {MAX_EPOCH} "
                f"(9999-12-31T23:59:59Z), got '{printable(raw[:40])}'"
            )
        when = _dt.datetime.fromtimestamp(int(digits), _dt.UTC)
    return when.strftime("%Y-%m-%dT%H:%M:%SZ")


def constraint_info(c: Constraint) -> ConstraintInfo:
    """The constraint as its kind shows it, limits in the display unit of its quantity."""
    kind = kind_of(c)
    return ConstraintInfo(kind.name, kind.formal(c), kind.quantity(c).unit, **kind.shown(c))


def requirement_result(
    req: Requirement, ev: Evaluation, d: Decision, decision: MethodDecision | None = None
) -> RequirementResult:
    """The entry of ``req``: the Monte Carlo's statistics ``d``; its verdict is that of
    ``decision`` when another method decided (``runs_to_decide`` then only if inconclusive)."""
    verdict = d.verdict if decision is None else verdict_of(decision, d.max_violation_rate)
    return RequirementResult(
        req.id,
        req.level,
        req.title,
        req.text,
        req.rationale,
        req.derives_from,
        constraint_info(constraint_of(req)),
        ev.quantity,
        verdict,
        d.runs,
        d.violations,
        d.missing,
        d.violation_rate,
        d.interval,
        d.confidence,
        d.max_violation_rate,
        d.runs_to_decide if verdict == "inconclusive" else None,
        summarize(ev),
        histogram(ev),
        decision,
    )


#: confidence of the interval an exact probability is checked against: stricter than any
#: acceptance, so that a disagreement means an error (model, simulation or integration)
CROSSCHECK_CONFIDENCE = 0.999


def analytic_data(model: Model) -> AnalyticReport:
    """The analytic evaluation of ``model`` (:func:`aebcheck.analysis.analytic.evaluate_analytically`)
    as it survives results.json (its JSON data read back), so that the Results it
    goes into equal their own round trip. No simulation: cheap."""
    from aebcheck.analysis.analytic import evaluate_analytically

    data = json.loads(json.dumps(evaluate_analytically(model).to_dict(), ensure_ascii=False, allow_nan=False))
    return AnalyticReport.from_dict(data)


def crosscheck(
    analytic: AnalyticReport, entries: Iterable[RequirementResult], confidence: float = CROSSCHECK_CONFIDENCE
) -> tuple[CrossCheck, ...]:
    """Every exact probability of ``analytic`` beside the simulated rate of the
    same requirement or budget (in the analytic report's order). The exact value
    agrees when ``[exact - error_bound, exact + error_bound]`` meets the
    Clopper-Pearson interval of the simulated violations at ``confidence``."""
    by_id = {e.id: e for e in entries}
    out = []
    for c in analytic.constraints:
        p, e = c.probability, by_id.get(c.requirement)
        if p is None or e is None or e.runs == 0:
            continue
        lo, hi = clopper_pearson(e.violations, e.runs, confidence)
        exact, err = float(p.value), float(p.error_bound)
        agrees = exact + err >= lo and exact - err <= hi
        out.append(CrossCheck(e.id, exact, err, e.violations, e.runs, e.violation_rate, (lo, hi), confidence, agrees))
    return tuple(out)


def _unmeasured(ev: Evaluation) -> Evaluation:
    """``ev`` on no instance at all: inconclusive, never passed."""
    empty = np.zeros(0, dtype=bool)
    return dataclasses.replace(ev, values=np.zeros(0), violated=empty, missing=empty)


def gantt_steps(
    model: Model, examples: Iterable[Counterexample]
) -> tuple[tuple[str, int, tuple[tuple[str, int], ...]], ...]:
    """Per counterexample ``(requirement, run, ((step, instant), ...))``: the steps of its
    constraint that occurred, where its Gantt charts are drawn."""
    out = []
    for c in examples:
        constraint = model.requirement(c.requirement).constraint
        assert constraint is not None
        named = [(s, c.steps.get(s, NEVER)) for s in kind_of(constraint).steps(constraint)]
        out.append((c.requirement, c.run, tuple((s, at) for s, at in named if at != NEVER)))
    return tuple(out)


def judge(
    model: Model,
    batch: Batch,
    *,
    seed: int,
    runs_requested: int | None = None,
    partial: bool = False,
    created: str | None = None,
    overrides: Mapping[str, str] | None = None,
    analytic: AnalyticReport | None = None,
    method: Method = DEFAULT_METHOD,
    rare: Mapping[str, MethodDecision] | None = None,
    evidence: Evidence | None = None,
    rows: Mapping[str, np.ndarray] | None = None,
) -> Results:
    """Judge the simulated runs: evaluate every constrained requirement of ``model``
    on ``batch``, decide its verdict and roll the verdicts up to the paragraphs;
    root causes for every ECREQ that does not pass. ``created`` defaults to
    :func:`created_timestamp`; ``overrides`` are the ``--set`` assignments the model
    was loaded with (recorded for the command line); ``analytic`` is
    :func:`analytic_data` of the model, if computed, and then checked against the
    simulated rates (:func:`crosscheck`). ``method`` says which evidence decides
    (:mod:`aebcheck.analysis.methods`): with ``exact`` or ``auto`` an exact probability of
    ``analytic`` decides its requirement; ``rare`` holds the importance-sampling decisions
    (:mod:`aebcheck.analysis.rare`) of requirements no exact value decides.

    ``evidence`` (recorded traces, ``docs/traces.md``) says that the rows of ``batch``
    are chain instances found in traces, not simulated runs: a requirement the traces
    cannot measure (``evidence.not_evaluable``) is judged on no instance (inconclusive,
    never passed), and there are no counterexamples (a recording cannot be replayed;
    the evidence locates every instance instead). ``rows`` (requirement id -> boolean
    mask over the batch) judges a requirement on those rows only: the instances of the
    chain its steps belong to, when a recording holds several (job instances of
    different tasks, a cause-effect chain)."""
    evaluations = evaluate_model(model, batch)
    # the violations per row for the root causes: a row outside a requirement's own does not violate it
    violated = {rid: ev.violated for rid, ev in evaluations.items()}
    for rid, mask in (rows or {}).items():
        ev = evaluations[rid]
        violated[rid] = ev.violated & mask
        evaluations[rid] = dataclasses.replace(
            ev, values=ev.values[mask], violated=ev.violated[mask], missing=ev.missing[mask]
        )
    if evidence is not None:
        for rid, _ in evidence.not_evaluable:
            evaluations[rid] = _unmeasured(evaluations[rid])
            violated[rid] = np.zeros(batch.runs, dtype=bool)
    decisions = {rid: decide(ev, model.requirement(rid).acceptance) for rid, ev in evaluations.items()}
    plain = {rid: requirement_result(model.requirement(rid), evaluations[rid], decisions[rid]) for rid in evaluations}
    ecreqs = [r.id for r in model.constrained if decides(r.level)]
    budgets = [r.id for r in model.constrained if not decides(r.level)]
    checks = crosscheck(analytic, [plain[rid] for rid in ecreqs + budgets]) if analytic is not None else ()
    chosen = _decisions(analytic, checks, decisions, method, rare or {}) if analytic is not None or rare else {}
    results = {
        rid: requirement_result(model.requirement(rid), evaluations[rid], decisions[rid], chosen[rid])
        if rid in chosen
        else plain[rid]
        for rid in evaluations
    }
    deciding = {rid: results[rid].verdict for rid in ecreqs}
    parents = {r.id: r.derives_from for r in model.requirements}

    trace = []
    for r in model.requirements:
        if r.constraint is None:
            verdict, ids = roll_up(r.id, parents, deciding)
            trace.append(TraceResult(r.id, r.level, r.title, r.text, r.rationale, r.derives_from, verdict, ids))
    paragraphs = []
    for p in model.paragraphs:
        verdict, ids = roll_up(p.id, parents, deciding)
        paragraphs.append(ParagraphResult(p.id, p.regulation, p.title, p.text, p.confirmed, verdict, ids))

    undecided = [rid for rid in ecreqs if deciding[rid] != "pass"]
    causes = root_causes(undecided, budgets, violated, parents)
    # the snapshot as JSON data, so that it survives results.json unchanged
    document = json.loads(json.dumps(thaw(model.document), ensure_ascii=False))
    info = ModelInfo(
        model.source,
        model.sha256,
        model.name,
        model.title,
        model.description,
        document,
        {str(k): str(v) for k, v in (overrides or {}).items()},
        dict(sorted(model.origins.items())),
    )
    replayed = (
        ()  # a recording is not replayed: the evidence locates the violating instances instead
        if evidence is not None
        else tuple(
            c for c in (counterexample(model, batch, rid, evaluations[rid], seed) for rid in undecided) if c is not None
        )
    )
    resources = (
        resource_report(model, seed, batch.runs, gantt_steps(model, replayed))
        if model.resources.used and evidence is None
        else None
    )
    if resources is not None and analytic is not None and analytic.resources is not None:
        resources = with_analytic(resources, analytic.resources)  # the response-time analysis' columns
    return Results(
        FORMAT,
        ToolInfo("aebcheck", __version__),
        info,
        int(seed),
        batch.runs,
        batch.runs if runs_requested is None else int(runs_requested),
        created_timestamp() if created is None else created,
        bool(partial),
        tuple(results[rid] for rid in ecreqs),
        tuple(results[rid] for rid in budgets),
        tuple(trace),
        tuple(paragraphs),
        tuple(causes),
        analytic,
        checks,
        replayed,
        ()
        if evidence is not None
        else tuple(separations(model, batch, seed, unexplained(undecided, evaluations, causes, replayed, partial))),
        method=method,
        rare=rare is not None,
        evidence=evidence,
        resources=resources,
    )


def unexplained(
    undecided: list[str],
    evaluations: Mapping[str, Evaluation],
    causes: list[RootCause],
    replayed: tuple[Counterexample, ...],
    partial: bool,
) -> list[tuple[str, Evaluation]]:
    """The ECREQs whose separations are ranked: not passing, with violating and passing
    runs, no budget whose violations go with theirs (lift > 1), and a counterexample
    (the replay proved the batch is the seed's, so the phases redrawn from the seed
    are the runs' own); none for partial results."""
    explained = {rc.requirement for rc in causes if rc.both > 0 and rc.lift is not None and rc.lift > 1.0}
    shown = {c.requirement for c in replayed}
    out = []
    for rid in undecided:
        ev = evaluations[rid]
        n_bad = int(ev.violated.sum())
        if not partial and rid not in explained and rid in shown and 0 < n_bad < ev.runs:
            out.append((rid, ev))
    return out


def _decisions(
    analytic: AnalyticReport | None,
    checks: tuple[CrossCheck, ...],
    mc: Mapping[str, Decision],
    method: Method,
    rare: Mapping[str, MethodDecision],
) -> dict[str, MethodDecision]:
    """Per requirement, the evidence that decides it when not the plain Monte Carlo: its
    exact probability where ``method`` lets it (:func:`exact_decides`: it decides, and
    under ``auto`` the Monte Carlo cannot and the two agree), else its
    importance-sampling decision if any."""
    agrees = {c.requirement: c.agrees for c in checks}
    out: dict[str, MethodDecision] = {}
    for c in analytic.constraints if analytic is not None else ():
        p = c.probability
        if p is None or c.requirement not in mc:
            continue
        m = mc[c.requirement]
        d = exact_decision(float(p.value), float(p.error_bound), m.verdict)
        if exact_decides(method, agrees.get(c.requirement, False), verdict_of(d, m.max_violation_rate), m.verdict):
            out[c.requirement] = d
    for rid, decision in rare.items():
        if rid in mc:
            out.setdefault(rid, dataclasses.replace(decision, monte_carlo=mc[rid].verdict))
    return out
