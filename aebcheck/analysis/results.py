"""``Results``: everything a verdict table or a dossier shows, as plain frozen data.

``Results.to_json()`` writes format 1 of ``results.json`` (``docs/results-format.md``,
``schemas/results.schema.json``); ``Results.from_json`` reads it back so that
``from_json(to_json(r)) == r``. The bytes are deterministic: fields in a fixed
order, the model snapshot in its file order, floats as Python's shortest
round-tripping repr, no wall-clock time except ``created``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any, TypeVar

from aebcheck.analysis.analytic.report import AnalyticReport
from aebcheck.analysis.counterexample import Counterexample, Lane
from aebcheck.analysis.evaluate import MeasuredQuantity
from aebcheck.analysis.methods import DEFAULT_METHOD, MethodDecision, overruled
from aebcheck.analysis.resources import BusRow, CoreRow, FrameRow, Gantt, ResourceReport, Simulated, TaskRow
from aebcheck.analysis.resultscheck import FORMAT as FORMAT  # re-exported: the format to_json writes
from aebcheck.analysis.resultscheck import ResultsError as ResultsError  # re-exported: what from_json raises
from aebcheck.analysis.resultscheck import check
from aebcheck.analysis.resultsfile import loads_bounded
from aebcheck.analysis.rootcause import RootCause
from aebcheck.analysis.separation import Separation
from aebcheck.analysis.stats import Verdict
from aebcheck.analysis.summary import Histogram, Summary
from aebcheck.analysis.verdicts import Decision, compliant
from aebcheck.model import constraints

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

    D = TypeVar("D", bound=DataclassInstance)


@dataclass(frozen=True)
class ToolInfo:
    name: str
    version: str


@dataclass(frozen=True)
class ModelInfo:
    """The model the results belong to; ``document`` is the composed snapshot
    (after ``extends`` and ``--set``), as JSON data; ``overrides`` the ``--set``
    assignments as given (``{"a.b": "20 Hz"}``, in command-line order), so that
    the command line can be written again."""

    path: str
    sha256: str
    name: str
    title: str
    description: str
    document: Mapping[str, Any]
    overrides: Mapping[str, str] = field(default_factory=dict)
    #: JSON pointer into ``document`` -> where it was written (``"file:line"`` or a ``--set``)
    origins: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ConstraintInfo:
    """A constraint as shown: its ``formal`` notation and limits in ``unit``.

    Latency and detection constraints use ``from_step``/``to_step`` (``within``
    for detection), deceleration ``from_step``/``to_step``/``min``, quantity
    constraints ``step``/``quantity``/``min``/``max``; unused fields are None.
    """

    kind: str
    formal: str
    unit: str
    from_step: str | None = None
    to_step: str | None = None
    step: str | None = None
    quantity: str | None = None
    min: float | None = None
    max: float | None = None
    within: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The constraint as results.json holds it (``from``, ``to``, ...): what its
        kind's ``term`` and ``allowed`` read."""
        return dict(_plain(self))


@dataclass(frozen=True)
class RequirementResult:
    """An ECREQ or a budget: its text, constraint, statistics and verdict."""

    id: str
    level: str
    title: str
    text: str
    rationale: str
    derives_from: tuple[str, ...]
    constraint: ConstraintInfo
    quantity: MeasuredQuantity
    verdict: Verdict
    runs: int
    violations: int  # including missing
    missing: int
    violation_rate: float
    interval: tuple[float, float]
    confidence: float
    max_violation_rate: float
    runs_to_decide: int | None
    summary: Summary
    histogram: Histogram
    #: the evidence that decided ``verdict`` when not the plain Monte Carlo (``run --method``,
    #: ``--rare``); None: the Monte Carlo's statistics above decided (not written to results.json)
    decision: MethodDecision | None = None


@dataclass(frozen=True)
class TraceResult:
    """A requirement above the ECREQs (LREQ, TREQ) with its rolled-up compliance."""

    id: str
    level: str
    title: str
    text: str
    rationale: str
    derives_from: tuple[str, ...]
    verdict: str  # complies | does-not-comply | not-demonstrated
    requirements: tuple[str, ...]  # the ECREQs beneath it


@dataclass(frozen=True)
class ParagraphResult:
    """A regulation paragraph and the compliance of the ECREQs beneath it."""

    id: str
    regulation: str
    title: str
    text: str
    confirmed: bool
    verdict: str  # complies | does-not-comply | not-demonstrated
    requirements: tuple[str, ...]
    #: the test cases that serve it (their verdicts roll up with the ECREQs'; absent from
    #: results.json when none)
    test_cases: tuple[str, ...] = ()


@dataclass(frozen=True)
class CrossCheck:
    """An exact (analytic) violation probability beside the Monte Carlo estimate
    of the same requirement or budget.

    ``interval`` is the two-sided Clopper-Pearson interval of ``violations`` in
    ``runs`` at ``confidence`` (stricter than the acceptance's, so that a
    disagreement points at a modelling or simulation error, not at chance);
    ``agrees`` is False when ``exact`` +- ``error_bound`` lies wholly outside it.
    """

    requirement: str
    exact: float
    error_bound: float
    violations: int
    runs: int
    violation_rate: float
    interval: tuple[float, float]
    confidence: float
    agrees: bool


@dataclass(frozen=True)
class CaseVerdict(Decision):
    """One (test case, requirement) cell of the test matrix: the requirement's
    :class:`~aebcheck.analysis.verdicts.Decision` over the case's runs, with its id and
    its constraint in the paper's notation."""

    requirement: str = ""
    formal: str = ""


@dataclass(frozen=True)
class CaseResult:
    """One test case (``test_cases:``): its scenario as the model states it, the
    paragraphs it serves, its verdict (``fail`` if a requirement fails, else
    ``inconclusive`` if one is, else ``pass``), one :class:`CaseVerdict` per requirement
    and ``counterexamples``: the worst violating run of each of its requirements that does
    not pass (:mod:`aebcheck.analysis.counterexample`, a run of the case's model,
    replayed by ``aebcheck replay --case ID``)."""

    id: str
    title: str
    paragraphs: tuple[str, ...]
    scenario: str
    verdict: Verdict
    requirements: tuple[CaseVerdict, ...]
    counterexamples: tuple[Counterexample, ...] = ()


@dataclass(frozen=True)
class RecordedTrace:
    """One recorded trace the verdicts were judged on (``aebcheck check``): its path as
    given, SHA-256, format, the instants (ns, the trace's time base) of its first and
    last event, the events read, the chain instances found in it and the events of
    entity types it skipped (type -> count)."""

    path: str
    sha256: str
    format: str
    start_ns: int
    end_ns: int
    events: int
    instances: int
    skipped: Mapping[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class InstanceRef:
    """Where a chain instance (a row of the statistics) is: in trace ``trace`` (an
    index into :attr:`Evidence.traces`), beginning at ``start_ns``; ``chain`` is its
    instance set (``"scenario"``, a job set or a cause-effect chain of the mapping)."""

    trace: int
    start_ns: int
    chain: str = "scenario"


@dataclass(frozen=True)
class Evidence:
    """What the verdicts rest on when it is not a simulation: ``source`` ``"traces"``
    (recorded traces, ``docs/traces.md``). ``instances`` locate every chain instance
    (one per row: ``runs`` of the results is their number); ``not_evaluable`` the
    requirements the traces cannot measure (``(id, reason)``: a step not mapped, a
    quantity not recorded),
    which are judged on no instance (inconclusive, never passed); ``tables`` further
    measurements of the traces as ``{"title", "columns", "rows"}``. At most the first
    10 000 instances are located (``runs`` counts them all)."""

    source: str
    traces: tuple[RecordedTrace, ...]
    mapping: str = ""  # the --mapping file as given; "" for the model's own section or aebcheck's names
    instances: tuple[InstanceRef, ...] = ()
    not_evaluable: tuple[tuple[str, str], ...] = ()
    tables: tuple[Mapping[str, Any], ...] = ()


@dataclass(frozen=True)
class Results:
    """One analysis: the model snapshot, the population and every verdict.

    ``runs`` is the number of runs evaluated; ``runs_requested`` differs from
    it only when ``partial`` (an interrupted simulation). ``analytic`` is the
    analytic evaluation (None when it was not computed; in results.json its
    ``to_dict()`` data) and ``crosscheck`` its exact probabilities beside the
    simulated rates. Both are optional in results.json (older files lack them),
    as are ``counterexamples``: the worst violating run of each ECREQ that does
    not pass, replayed job by job. ``evidence`` is None for a simulation and
    absent from its results.json (so a simulation's file is as before); for
    recorded traces it says which (:class:`Evidence`), and a "run" is a chain instance.
    """

    format: int
    tool: ToolInfo
    model: ModelInfo
    seed: int
    runs: int
    runs_requested: int
    created: str
    partial: bool
    requirements: tuple[RequirementResult, ...]
    budgets: tuple[RequirementResult, ...]
    trace: tuple[TraceResult, ...]
    paragraphs: tuple[ParagraphResult, ...]
    root_causes: tuple[RootCause, ...]
    analytic: AnalyticReport | None = None
    crosscheck: tuple[CrossCheck, ...] = ()
    counterexamples: tuple[Counterexample, ...] = ()
    separations: tuple[Separation, ...] = ()
    #: ``run --method`` (written only when not the default ``mc``) and ``--rare``
    #: (written only when true), so that the Reproduce command can repeat them
    method: str = DEFAULT_METHOD
    rare: bool = False
    #: the test matrix, one entry per case (absent from results.json when the model has none)
    test_cases: tuple[CaseResult, ...] = ()
    evidence: Evidence | None = None
    #: a model with resources: its cores, tasks and buses (aebcheck.analysis.resources);
    #: absent from results.json otherwise, so the results of other models are unchanged
    resources: ResourceReport | None = None

    def compliant(self, allow_inconclusive: bool = False) -> bool:
        """Every requirement (ECREQ) passes, and every test case; budgets do not decide."""
        verdicts = [r.verdict for r in self.requirements] + [c.verdict for c in self.test_cases]
        return compliant(verdicts, allow_inconclusive)

    def deciding_methods(self) -> tuple[str, ...]:
        """The methods other than the plain Monte Carlo that decided a verdict
        (``MethodDecision.method``, sorted; empty: the Monte Carlo decided every one)."""
        return tuple(sorted({e.decision.method for e in self.requirements + self.budgets if e.decision is not None}))

    def overruled(self) -> tuple[tuple[RequirementResult, CrossCheck, Verdict], ...]:
        """The conclusive Monte Carlo verdicts that ``--method auto`` kept although their
        exact value, which agrees with them, gives the other verdict (``--method exact``
        decides by it; docs/statistics.md, Methods): ``(entry, its cross-check, the exact
        verdict)`` in table order."""
        if self.method != "auto":
            return ()
        checks = {c.requirement: c for c in self.crosscheck if c.agrees}
        out = []
        for e in (*self.requirements, *self.budgets):
            c = checks.get(e.id)
            if e.decision is None and c is not None:
                other = overruled(e.verdict, c.exact, c.error_bound, e.max_violation_rate)
                if other is not None:
                    out.append((e, c, other))
        return tuple(out)

    def methods_stated(self) -> bool:
        """Must the outputs state the method (``--method``, ``--rare``)? When it is not
        the default or another method decided a verdict; else the Monte Carlo decided
        everything, as before the option existed, and the outputs keep their bytes."""
        return self.method != DEFAULT_METHOD or self.rare or bool(self.deciding_methods())

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = _plain(self)
        if not data["separations"]:  # optional: results without it keep their bytes
            del data["separations"]
        if not self.test_cases:  # a model without a test matrix: results.json as before
            del data["test_cases"]
        for c in data.get("test_cases", []):
            if not c["counterexamples"]:  # a case that passes: its entry as before
                del c["counterexamples"]
        for p in data["paragraphs"]:
            if not p["test_cases"]:
                del p["test_cases"]
        if self.evidence is None:  # a simulation's results.json is unchanged by the field
            del data["evidence"]
        if data["resources"] is None:
            del data["resources"]
        return data

    def to_json(self) -> str:
        """The results.json text (UTF-8, 2-space indent, trailing newline)."""
        return json.dumps(self.to_dict(), indent=2, ensure_ascii=False, allow_nan=False) + "\n"

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, validate: bool = True) -> Results:
        """The results of JSON data; raises :class:`ResultsError` (with the JSON
        pointer of every bad value) unless the data passes
        :func:`aebcheck.analysis.resultscheck.check`. ``validate=False`` reads the
        structure only (every field, no judgement of the values): for data a
        program made, such as ``Results.to_dict()`` handed to a renderer."""
        if validate:
            check(data)
        try:
            return _results(data)
        except (KeyError, TypeError, ValueError) as exc:  # a gap in the check: still no traceback
            raise ResultsError(f"malformed results.json: {exc!r}") from None

    @classmethod
    def from_json(cls, text: str) -> Results:
        """The results of a results.json text, read within the limits of
        :func:`~aebcheck.analysis.resultsfile.loads_bounded` (size, nesting, values;
        strict JSON), then :meth:`from_dict`."""
        return cls.from_dict(loads_bounded(text))


# --- serialisation -------------------------------------------------------------------

#: per dataclass, Python field name -> JSON key, where they differ (the analytic
#: report's ``from_step`` stays ``from_step``)
_RENAME: dict[type, dict[str, str]] = {ConstraintInfo: {"from_step": "from", "to_step": "to"}}
#: per dataclass, fields left out of the JSON when they hold this default: keys added
#: after the committed reports, absent where the feature is not used (docs/results-format.md)
_OMITTED: dict[type, dict[str, Any]] = {
    RequirementResult: {"decision": None},
    Results: {"method": DEFAULT_METHOD, "rare": False},
}


def _plain(obj: Any) -> Any:
    """Dataclasses to dicts in field order, tuples to lists; floats stay floats. A field
    marked ``omit_none`` (a later addition, e.g. the analytic report's ``resources``) is left
    out while it is None, so the JSON of what does not use it stays as it was."""
    if hasattr(obj, "__dataclass_fields__"):
        rename, omitted = _RENAME.get(type(obj), {}), _OMITTED.get(type(obj), {})
        return {
            rename.get(f.name, f.name): _plain(getattr(obj, f.name))
            for f in fields(obj)
            if (f.name not in omitted or getattr(obj, f.name) != omitted[f.name])
            and not (f.metadata.get("omit_none") and getattr(obj, f.name) is None)
        }
    if isinstance(obj, (tuple, list)):
        return [_plain(x) for x in obj]
    if isinstance(obj, Mapping):
        return {str(k): _plain(v) for k, v in obj.items()}
    return obj


def _build(cls: type[D], data: Mapping[str, Any], **nested: Any) -> D:
    """``cls(**data)`` with JSON keys mapped back, lists as tuples, and ``nested``
    overriding fields that hold dataclasses. A missing required key raises TypeError."""
    kwargs = {}
    rename = _RENAME.get(cls, {})
    for f in fields(cls):
        key = rename.get(f.name, f.name)
        if f.name in nested:
            kwargs[f.name] = nested[f.name]
        elif key in data:
            value = data[key]
            kwargs[f.name] = tuple(value) if isinstance(value, list) else value
    unknown = set(data) - {rename.get(f.name, f.name) for f in fields(cls)}
    if unknown:
        raise ValueError(f"unknown field(s) {sorted(unknown)} in {cls.__name__}")
    return cls(**kwargs)


def _requirement(d: Mapping[str, Any]) -> RequirementResult:
    constraints.kind(d["constraint"]["kind"])  # the dossier shows it through its kind: unknown is malformed
    return _build(
        RequirementResult,
        d,
        constraint=_build(ConstraintInfo, d["constraint"]),
        quantity=_build(MeasuredQuantity, d["quantity"]),
        summary=_build(Summary, d["summary"]),
        histogram=_build(Histogram, d["histogram"]),
        interval=tuple(d["interval"]),
        decision=None if d.get("decision") is None else _decision(d["decision"]),
    )


def _decision(d: Mapping[str, Any]) -> MethodDecision:
    return _build(MethodDecision, d, interval=tuple(d["interval"]), bias=dict(d.get("bias", {})))


def _results(d: Mapping[str, Any]) -> Results:
    return _build(
        Results,
        d,
        tool=_build(ToolInfo, d["tool"]),
        model=_build(
            ModelInfo,
            d["model"],
            document=d["model"]["document"],
            overrides=dict(d["model"].get("overrides", {})),
            origins=dict(d["model"].get("origins", {})),
        ),
        requirements=tuple(_requirement(r) for r in d["requirements"]),
        budgets=tuple(_requirement(r) for r in d["budgets"]),
        trace=tuple(_build(TraceResult, t) for t in d["trace"]),
        paragraphs=tuple(_build(ParagraphResult, p) for p in d["paragraphs"]),
        root_causes=tuple(_build(RootCause, rc) for rc in d["root_causes"]),
        analytic=None if d.get("analytic") is None else AnalyticReport.from_dict(d["analytic"]),
        crosscheck=tuple(_build(CrossCheck, c, interval=tuple(c["interval"])) for c in d.get("crosscheck", [])),
        counterexamples=tuple(_counterexample(c) for c in d.get("counterexamples", [])),
        separations=tuple(_build(Separation, x) for x in d.get("separations", [])),
        test_cases=tuple(
            _build(
                CaseResult,
                c,
                requirements=tuple(
                    _build(CaseVerdict, v, interval=tuple(v["interval"])) for v in c.get("requirements", [])
                ),
                counterexamples=tuple(_counterexample(x) for x in c.get("counterexamples", [])),
            )
            for c in d.get("test_cases", [])
        ),
        evidence=None if d.get("evidence") is None else _evidence(d["evidence"]),
        resources=None if d.get("resources") is None else _resources(d["resources"]),
    )


def _evidence(d: Mapping[str, Any]) -> Evidence:
    return _build(
        Evidence,
        d,
        traces=tuple(_build(RecordedTrace, t, skipped=dict(t.get("skipped", {}))) for t in d["traces"]),
        instances=tuple(_build(InstanceRef, i) for i in d.get("instances", [])),
        not_evaluable=tuple((str(a), str(b)) for a, b in d.get("not_evaluable", [])),
        tables=tuple(dict(t) for t in d.get("tables", [])),
    )


def _resources(d: Mapping[str, Any]) -> ResourceReport:
    """The resources section (:mod:`aebcheck.analysis.resources`); the Gantt rows are
    nested lists in JSON, tuples here."""

    def deep(x: Any) -> Any:
        return tuple(deep(v) for v in x) if isinstance(x, list) else x

    def rows(cls: type[D], items: Any) -> tuple[D, ...]:
        return tuple(_build(cls, x, simulated=_build(Simulated, x["simulated"])) for x in items)

    return _build(
        ResourceReport,
        d,
        cores=tuple(_build(CoreRow, c) for c in d["cores"]),
        tasks=rows(TaskRow, d["tasks"]),
        buses=tuple(_build(BusRow, b, frames=rows(FrameRow, b["frames"])) for b in d["buses"]),
        gantt=tuple(
            _build(Gantt, g, window=deep(g["window"]), jobs=deep(g["jobs"]), frames=deep(g["frames"]))
            for g in d.get("gantt", [])
        ),
    )


def _counterexample(d: Mapping[str, Any]) -> Counterexample:
    lanes = tuple(
        _build(Lane, lane, jobs=tuple((int(a), None if o is None else int(o), bool(p)) for a, o, p in lane["jobs"]))
        for lane in d["lanes"]
    )
    return _build(Counterexample, d, steps=dict(d["steps"]), window=tuple(d["window"]), lanes=lanes)
