"""Importance sampling of a requirement's violation probability, the bias chosen by the
cross-entropy method (``run --rare``; docs/statistics.md, "Importance sampling").

The biased runs come from :mod:`aebcheck.sim.rare` (a tilt of the log-odds of the
behaviors' Bernoulli draws, one parameter per bin of the nominal probability; part
probabilities of the random phases; the laws of the execution times drawn in the
requirement's window). With ``n``
biased runs, likelihood ratios ``W_i`` (nominal over biased) and violation indicators
``I_i``, ``Y_i = W_i I_i`` are independent with mean ``P`` (the nominal violation
probability), so ``P^ = mean(Y)`` is unbiased and, by the central limit theorem,
``P^ +- z_(1-alpha/2) s_Y / sqrt(n)`` is an interval of asymptotic level ``1 - alpha``.
The final runs are drawn from the defensive mixture ``DEFENSIVE p + (1 - DEFENSIVE) q``
(Hesterberg 1995; :meth:`aebcheck.sim.rare.WeightedBatch.weights`): every weight is at most
``1 / DEFENSIVE``, so violating runs the tilt almost never draws are still drawn by the nominal
share and the estimate's variance is bounded; the pilot stages draw from the tilt alone.
The cross-entropy method (Rubinstein & Kroese 2004; as Zhao et al., IEEE T-ITS 2016, use it
for automated-vehicle evaluation) picks the tilt: from pilot runs under the current tilt, each
bin's parameter maximises the likelihood-ratio-weighted log likelihood of the violating
runs' draws (closed-form condition, solved by bisection); while a pilot sees too few
violations the tilt is raised by a fixed step instead (the requirement's margin is flat
where no detection is missing, so the method's usual quantile levels do not move).
"""

from __future__ import annotations

import concurrent.futures as cf
import math
from dataclasses import dataclass
from statistics import NormalDist

import numpy as np

from aebcheck.analysis.analytic.report import AnalyticReport
from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.methods import IMPORTANCE, Method, MethodDecision
from aebcheck.analysis.stats import clopper_pearson
from aebcheck.analysis.verdicts import decides
from aebcheck.model import resources as res
from aebcheck.model.constraints import kind_of
from aebcheck.model.types import Model
from aebcheck.model.units import format_ns
from aebcheck.sim.rare import (
    EDGES,
    NOMINAL,
    PHASE_BINS,
    Tilt,
    WeightedBatch,
    Window,
    execution_streams,
    nominal_law,
    simulate_tilted,
    stage_seed,
    window_of,
)
from aebcheck.sim.run import plan_for
from aebcheck.sim.trace import Batch

#: pilot runs per cross-entropy stage
PILOT_RUNS = 1000
#: violating pilot runs a cross-entropy update needs (fewer: raise the tilt by LADDER)
ELITE = 20
LADDER = 1.5
#: the largest tilt of a bin's log-odds (a success at most e^8 ~ 3000 times less likely)
MAX_THETA = 8.0
#: cross-entropy stages at most; stop earlier when no bin's tilt moves by more than CONVERGED
MAX_STAGES = 6
CONVERGED = 0.2
#: smoothing of the update (new = SMOOTHING * estimate + (1 - SMOOTHING) * old; Rubinstein &
#: Kroese 2004, section 4.2), and the effective number of violating runs' draws a bin needs
#: for its update (fewer: it keeps its tilt, so that a handful of draws cannot push it to the cap)
SMOOTHING = 0.7
MIN_BIN_DRAWS = 10.0
#: a random phase's parts: updated from an effective 50 violating runs, each kept at least a
#: quarter as likely as uniform (so a phase's likelihood ratio stays below 4)
MIN_PHASE_RUNS = 50.0
PHASE_FLOOR = 0.25 / PHASE_BINS
#: an empirical execution time's value keeps at least this share of its nominal probability
#: (so its factor p_i / q_i stays below about 5); on a ladder step (too few violations) every
#: execution time's law moves halfway to uniform (over an empirical time's possible values)
EMPIRICAL_FLOOR = 0.25
#: the final runs' stage (its seed, :func:`aebcheck.sim.rare.stage_seed`)
FINAL_STAGE = 1 << 16
#: the nominal share of the defensive mixture the final runs are drawn from (Hesterberg 1995:
#: weights at most 1 / DEFENSIVE = 10, at most 1 / (1 - DEFENSIVE) ~ 1.11 times the runs of
#: the tilt alone for a rare violation; docs/statistics.md)
DEFENSIVE = 0.1
#: below these, the normal interval of the weighted mean is not trusted and the estimate
#: does not decide: violating runs, and their effective sample size
MIN_HITS = 30
MIN_ESS = 30.0


@dataclass(frozen=True)
class Estimate:
    """An importance-sampling estimate: ``P^``, its interval at ``confidence``, the biased
    runs, the violating ones (``hits``), their effective sample size
    ``(sum Y)^2 / sum Y^2``, the tilt used, the cross-entropy stages run and the defensive
    mixture's nominal share (0: the tilt alone)."""

    estimate: float
    interval: tuple[float, float]
    confidence: float
    runs: int
    hits: int
    ess: float
    tilt: Tilt
    stages: int
    defensive: float = 0.0

    @property
    def trustworthy(self) -> bool:
        return self.hits >= MIN_HITS and self.ess >= MIN_ESS


def weighted_interval(y: np.ndarray, confidence: float) -> tuple[float, tuple[float, float], float]:
    """``(P^, (lower, upper), ESS)`` of the weighted indicators ``y`` (``W_i I_i``): the
    mean, the normal interval ``P^ +- z s / sqrt(n)`` clipped to [0, 1], and the effective
    sample size of the non-zero terms (0 without any)."""
    n = int(y.size)
    est = float(y.mean()) if n else 0.0
    se = float(y.std(ddof=1)) / math.sqrt(n) if n > 1 else math.inf
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    total, squares = float(y.sum()), float((y * y).sum())
    ess = total * total / squares if squares > 0 else 0.0
    return est, (max(0.0, est - z * se), min(1.0, est + z * se)), ess


def ce_update(wb: WeightedBatch, violated: np.ndarray, tilt: Tilt, least: Floors | None = None) -> Tilt:
    """The cross-entropy update of ``tilt`` from biased runs ``wb``: per bin the ``theta``
    with ``sum_j W_j sigmoid(logit p_j - theta) = sum_j W_j x_j`` over the biased draws
    ``(p_j, x_j)`` of the violating runs, ``W_j`` their run's likelihood ratio (scaled: the
    condition is homogeneous in W); a bin without such draws keeps its tilt. The phases'
    and the execution times' laws: :func:`_phase_update`, :func:`_execution_update` (with
    the floors ``least``, :func:`floors`)."""
    runs = np.flatnonzero(violated)
    if runs.size == 0:
        return tilt
    w = np.exp(wb.log_weight[runs] - wb.log_weight[runs].max())
    counts = wb.offsets[runs + 1] - wb.offsets[runs]
    take = np.concatenate([np.arange(wb.offsets[r], wb.offsets[r + 1]) for r in runs])
    p, x, wj = wb.p[take], wb.hit[take].astype(float), np.repeat(w, counts)
    bins = np.clip(np.searchsorted(np.array(EDGES), p, side="right") - 1, 0, len(tilt.thetas) - 1)
    thetas = list(tilt.thetas)
    for b in range(len(thetas)):
        sel = bins == b
        weight = wj[sel]
        if not sel.any() or float(weight.sum()) ** 2 < MIN_BIN_DRAWS * float((weight * weight).sum()):
            continue
        logit, target = np.log(p[sel] / (1 - p[sel])), float((weight * x[sel]).sum())
        lo, hi = -MAX_THETA, MAX_THETA
        for _ in range(60):  # sum W sigmoid(logit - theta) decreases in theta
            mid = 0.5 * (lo + hi)
            if float((weight / (1.0 + np.exp(mid - logit))).sum()) > target:
                lo = mid
            else:
                hi = mid
        thetas[b] = SMOOTHING * 0.5 * (lo + hi) + (1.0 - SMOOTHING) * thetas[b]
    executions = _execution_update(wb, runs, w, tilt, least or {})
    return Tilt(tilt.edges, tuple(thetas), _phase_update(wb.parts[runs], w, tilt), executions, tilt.window)


def _phase_update(parts: np.ndarray, w: np.ndarray, tilt: Tilt) -> tuple[tuple[float, ...], ...]:
    """The cross-entropy update of the phases' part probabilities: the violating runs'
    weighted frequencies (the maximum-likelihood estimate of a categorical law), smoothed,
    at least :data:`PHASE_FLOOR` each; kept while their effective number is below
    :data:`MIN_PHASE_RUNS`."""
    uniform = (1.0 / PHASE_BINS,) * PHASE_BINS
    old = tilt.phases or (uniform,) * parts.shape[1]
    if float(w.sum()) ** 2 < MIN_PHASE_RUNS * float((w * w).sum()):
        return tilt.phases
    out = []
    for j in range(parts.shape[1]):
        freq = np.bincount(parts[:, j], weights=w, minlength=PHASE_BINS) / float(w.sum())
        mix = np.maximum(SMOOTHING * freq + (1.0 - SMOOTHING) * np.array(old[j]), PHASE_FLOOR)
        out.append(tuple(float(x) for x in mix / mix.sum()))
    return tuple(out)


#: per execution-time stream, the floor of its law (:func:`floors`)
Floors = dict[tuple[int, int], tuple[float, ...]]


def floors(model: Model) -> Floors:
    """The least probability of each category of each execution-time stream's law: a
    uniform time's parts :data:`PHASE_FLOOR`, an empirical time's values
    :data:`EMPIRICAL_FLOOR` of their nominal probability."""
    uniform = (PHASE_FLOOR,) * PHASE_BINS
    return {
        key: tuple(EMPIRICAL_FLOOR * p for p in nominal_law(e)) if isinstance(e, res.Empirical) else uniform
        for key, e, _ in execution_streams(plan_for(model))
    }


def _execution_update(
    wb: WeightedBatch, runs: np.ndarray, w: np.ndarray, tilt: Tilt, least: Floors
) -> tuple[tuple[tuple[int, int], tuple[float, ...]], ...]:
    """The cross-entropy update of the execution times' laws: per stream, the weighted
    frequencies of the categories (uniform: parts; empirical: values) of its biased draws in
    the violating ``runs`` (weights ``w``, one per run, each draw counted: the
    maximum-likelihood estimate of a categorical law from the runs' draws), smoothed, at
    least ``least[stream]`` each (:func:`floors`; none: 0); kept while the effective number of
    violating runs with a draw of the stream is below :data:`MIN_PHASE_RUNS`."""
    if not tilt.executions:
        return ()
    starts, stops = wb.exec_offsets[runs], wb.exec_offsets[runs + 1]
    take = np.concatenate([np.arange(a, b) for a, b in zip(starts, stops, strict=True)])
    slot, cat, wj = wb.exec_slot[take], wb.exec_cat[take], np.repeat(w, stops - starts)
    run_of = np.repeat(np.arange(runs.size), stops - starts)
    out = []
    for s, (key, old) in enumerate(tilt.executions):
        sel = slot == s
        per_run = w[np.unique(run_of[sel])]
        if not sel.any() or float(per_run.sum()) ** 2 < MIN_PHASE_RUNS * float((per_run * per_run).sum()):
            out.append((key, old))
            continue
        freq = np.bincount(cat[sel], weights=wj[sel], minlength=len(old)) / float(wj[sel].sum())
        mix = np.maximum(SMOOTHING * freq + (1.0 - SMOOTHING) * np.array(old), least.get(key, 0.0))
        out.append((key, tuple(float(x) for x in mix / mix.sum())))
    return tuple(out)


def _ladder(tilt: Tilt, used: set[int], least: Floors) -> Tilt | None:
    """The next tilt when too few pilot runs violate: the tilt of each bin that draws
    raised by :data:`LADDER` (at most :data:`MAX_THETA`), every execution time's law halfway
    to uniform over the categories it can draw (at least ``least``, :func:`floors`); None
    when neither moves any more."""
    thetas = tuple(min(MAX_THETA, th + LADDER) if b in used else th for b, th in enumerate(tilt.thetas))
    executions = []
    for key, law in tilt.executions:
        support = np.array(law) > 0
        mix = np.where(support, np.maximum(0.5 * np.array(law) + 0.5 / support.sum(), least.get(key, 0.0)), 0.0)
        executions.append((key, tuple(float(x) for x in mix / mix.sum())))
    pairs = zip(executions, tilt.executions, strict=True)
    moved = any(a != b for a, b in zip(thetas, tilt.thetas, strict=True)) or any(
        abs(a - b) > 1e-3 for (_, new), (_, old) in pairs for a, b in zip(new, old, strict=True)
    )
    return Tilt(tilt.edges, thetas, tilt.phases, tuple(executions), tilt.window) if moved else None


def requirement_window(model: Model, rid: str) -> Window | None:
    """The window of ``rid`` (:func:`aebcheck.sim.rare.window_of`): from its ``from`` step
    to its ``to`` step, or from the run's start to its one step, or the whole run."""
    c = model.requirement(rid).constraint
    kind = kind_of(c)
    steps = dict(zip(kind.step_fields, kind.steps(c), strict=True))
    if "from" in steps and "to" in steps:
        return window_of(model, steps["from"], steps["to"])
    named = list(steps.values())
    return window_of(model, None, named[-1] if named else None)


def start_tilt(model: Model, rid: str, executions: bool = True) -> Tilt:
    """The cross-entropy method's first tilt for ``rid``: nothing biased, and with
    ``executions`` each random execution time at its own law in ``rid``'s window (its draws
    there recorded for the update); :data:`NOMINAL` for a model whose execution times are
    fixed, so that its numbers are those of before."""
    streams = execution_streams(plan_for(model))
    window = requirement_window(model, rid) if executions and streams else None
    if window is None:
        return NOMINAL
    return Tilt(EDGES, NOMINAL.thetas, (), tuple((key, nominal_law(e)) for key, e, _ in streams), window)


def drawn_bins(wb: WeightedBatch, tilt: Tilt) -> set[int]:
    """The bins of ``tilt`` that hold a biased draw of ``wb``."""
    return {tilt.bin(float(p)) for p in np.unique(wb.p)}


def cross_entropy(
    model: Model,
    rid: str,
    seed: int,
    *,
    pilot: int = PILOT_RUNS,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    executions: bool = True,
) -> tuple[Tilt, int] | None:
    """The tilt for requirement ``rid`` and the stages it took; None when the model has
    neither a Bernoulli draw nor an execution time drawn in ``rid``'s window to bias.
    ``executions=False``: the execution times are not biased (the method before they were)."""
    tilt, stage = start_tilt(model, rid, executions), 0
    least = floors(model) if tilt.executions else {}
    for stage in range(1, MAX_STAGES + 1):
        wb = simulate_tilted(model, pilot, stage_seed(seed, stage), tilt, executor=executor, jobs=jobs)
        if wb.p.size == 0 and wb.exec_slot.size == 0:
            return None
        violated = evaluate_model(model, wb.batch)[rid].violated
        if int(np.count_nonzero(violated)) >= ELITE:
            new = ce_update(wb, violated, tilt, least)
            moved = max(abs(a - b) for a, b in zip(new.thetas, tilt.thetas, strict=True))
            before = tilt.phases or ((1.0 / PHASE_BINS,) * PHASE_BINS,) * len(new.phases)
            laws = [(a, b) for a, b in zip(new.phases, before, strict=False)]  # relative to uniform
            laws += [(a, b) for (_, a), (_, b) in zip(new.executions, tilt.executions, strict=True)]
            for a, b in laws:
                moved = max(moved, len(a) * max(abs(x - y) for x, y in zip(a, b, strict=True)))
            tilt = new
            if moved < CONVERGED:
                break
        else:  # too few violations to learn from: raise the tilt of the bins that draw
            raised = _ladder(tilt, drawn_bins(wb, tilt), least)
            if raised is None:
                break
            tilt = raised
    return tilt, stage


def importance_estimate(
    model: Model,
    rid: str,
    seed: int,
    runs: int,
    *,
    tilt: Tilt | None = None,
    pilot: int = PILOT_RUNS,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    executions: bool = True,
    defensive: float = DEFENSIVE,
) -> Estimate | None:
    """The importance-sampling estimate of ``rid``'s violation probability from ``runs``
    biased runs, under ``tilt`` or the one :func:`cross_entropy` chooses (``executions``:
    there), each run drawn from the defensive mixture of nominal share ``defensive`` (0: the
    tilt alone); None when there is nothing to bias."""
    stages = 0
    if tilt is None:
        found = cross_entropy(model, rid, seed, pilot=pilot, executor=executor, jobs=jobs, executions=executions)
        if found is None:
            return None
        tilt, stages = found
    final = stage_seed(seed, FINAL_STAGE)
    wb = simulate_tilted(model, runs, final, tilt, executor=executor, jobs=jobs, alpha=defensive)
    violated = evaluate_model(model, wb.batch)[rid].violated
    y = np.where(violated, wb.weights(), 0.0)
    confidence = model.requirement(rid).acceptance.confidence
    est, interval, ess = weighted_interval(y, confidence)
    return Estimate(est, interval, confidence, runs, int(np.count_nonzero(violated)), ess, tilt, stages, defensive)


def bias_of(
    tilt: Tilt, phase_names: tuple[str, ...] = (), model: Model | None = None, defensive: float = 0.0
) -> dict[str, float]:
    """The tilt as ``{"theta p in [a, b)": theta}`` for the biased bins, for each biased
    phase ``{"phase <function> part k/8": probability}`` (uniform: 0.125), and for each
    execution time of ``model`` biased in the window ``{"execution <name> part k/8": p}``
    (uniform) or ``{"execution <name> value <time>": p}`` (empirical); first, with a
    defensive mixture, ``{"defensive mixture nominal share": defensive}``."""
    out = {"defensive mixture nominal share": defensive} if defensive > 0 else {}
    out |= {
        f"theta p in [{a:g}, {b:g})": round(th, 6)
        for a, b, th in zip(tilt.edges, tilt.edges[1:], tilt.thetas, strict=False)
        if th != 0.0
    }
    for name, weights in zip(phase_names, tilt.phases, strict=False):
        out.update({f"phase {name} part {k + 1}/{PHASE_BINS}": round(w, 6) for k, w in enumerate(weights)})
    streams = {key: (e, name) for key, e, name in execution_streams(plan_for(model))} if model is not None else {}
    for key, law in tilt.executions:
        if key not in streams:
            continue
        e, name = streams[key]
        if isinstance(e, res.Empirical):
            values = zip(e.values_ns, law, strict=True)
            out.update({f"execution {name} value {format_ns(v)}": round(q, 6) for v, q in values})
        else:
            out.update({f"execution {name} part {k + 1}/{PHASE_BINS}": round(q, 6) for k, q in enumerate(law)})
    return out


def importance_decision(
    model: Model,
    rid: str,
    seed: int,
    runs: int,
    *,
    pilot: int | None = None,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
) -> tuple[MethodDecision | None, str]:
    """``(decision, note)``: the decision of ``rid`` by importance sampling when its
    estimate is trustworthy (:attr:`Estimate.trustworthy`), else None and why not.
    ``monte_carlo`` is filled in by the judge, which knows the plain runs. ``pilot``:
    runs per cross-entropy stage (default :data:`PILOT_RUNS`)."""
    pilot = pilot or PILOT_RUNS
    est = importance_estimate(model, rid, seed, runs, pilot=pilot, executor=executor, jobs=jobs)
    if est is None:
        return None, (
            f"{rid}: importance sampling not used: no behavior draws a Bernoulli success and no execution time "
            "is drawn in the requirement's window to bias"
        )
    note = f"cross-entropy: {est.stages} stages of {pilot} pilot runs"
    if not est.trustworthy:
        return None, (
            f"{rid}: importance sampling not used: {est.hits} violating of {est.runs} biased runs, effective "
            f"sample size {est.ess:.1f} (needs at least {MIN_HITS} and {MIN_ESS:g}); the Monte Carlo decides"
        )
    decision = MethodDecision(
        IMPORTANCE,
        est.estimate,
        est.interval,
        "inconclusive",
        confidence=est.confidence,
        runs=est.runs,
        hits=est.hits,
        ess=est.ess,
        bias=bias_of(
            est.tilt, tuple(model.functions[f].id for f, _, _ in plan_for(model).random_phases), model, est.defensive
        ),
        note=note,
    )
    return decision, ""


def contradicted(rid: str, decision: MethodDecision, violations: int, runs: int) -> str | None:
    """Why ``decision`` must not decide ``rid``, or None: the plain Monte Carlo's own
    ``violations`` of ``runs`` (the cross-check beside it) contradict it when their
    Clopper-Pearson interval at the decision's confidence and the importance-sampling
    interval are disjoint (the biased runs may miss violations the tilt hardly draws:
    docs/statistics.md, "Defensive mixture"); the Monte Carlo decides then."""
    confidence = decision.confidence or 0.95
    lo, hi = clopper_pearson(violations, runs, confidence)
    if decision.interval[1] >= lo and decision.interval[0] <= hi:
        return None
    return (
        f"{rid}: importance sampling not used: its interval [{decision.interval[0]:.3g}, {decision.interval[1]:.3g}] "
        f"and the plain Monte Carlo's ({violations} of {runs} runs, [{lo:.3g}, {hi:.3g}] @{confidence * 100:g} %) "
        "do not overlap: the biased runs may miss violations the bias hardly draws; the Monte Carlo decides"
    )


def crosschecked(
    model: Model, batch: Batch, decisions: dict[str, MethodDecision]
) -> tuple[dict[str, MethodDecision], list[str]]:
    """``(kept, notes)``: the importance-sampling ``decisions`` that the plain runs
    ``batch`` do not contradict (:func:`contradicted`), and a note for each one dropped."""
    if not decisions:
        return decisions, []
    evaluations = evaluate_model(model, batch)
    kept, notes = {}, []
    for rid, d in decisions.items():
        note = contradicted(rid, d, evaluations[rid].violations, evaluations[rid].runs)
        if note is None:
            kept[rid] = d
        else:
            notes.append(note)
    return kept, notes


def candidates(model: Model, analytic: AnalyticReport | None, method: Method) -> list[str]:
    """The requirements importance sampling is for: the ECREQs with a positive accepted
    rate (zero tolerance is decided by counting) that no exact probability decides under
    ``method``."""
    exact = {c.requirement for c in (analytic.constraints if analytic else ()) if c.probability is not None}
    return [
        r.id
        for r in model.constrained
        if decides(r.level) and r.acceptance.max_violation_rate > 0 and (method == "mc" or r.id not in exact)
    ]
