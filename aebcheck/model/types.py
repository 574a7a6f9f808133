"""The loaded model: frozen dataclasses, SI units, integer-nanosecond times.

Nothing downstream of :mod:`aebcheck.model` sees YAML or unit strings. Mappings
in the YAML (keyed by id) become tuples in file order; use the ``Model`` lookup
helpers to find an element by id.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Mapping, Union

from aebcheck.model.constraints import (  # noqa: F401 (re-exported)
    QUANTITIES,
    QUANTITY_DIMENSIONS,
    Constraint,
    DecelerationConstraint,
    DetectionConstraint,
    LatencyConstraint,
    QuantityConstraint,
)

# --- ontology -----------------------------------------------------------------

#: Requirement levels, from the paper's ontology (section III-B): legal language,
#: technical language, event-chain requirement, white-box requirement (budget).
Level = Literal["LREQ", "TREQ", "ECREQ", "budget"]
LEVELS: tuple[str, ...] = ("LREQ", "TREQ", "ECREQ", "budget")


@dataclass(frozen=True)
class Paragraph:
    """A digitized paragraph of a regulation: the root of a traceability chain.

    ``confirmed`` is False when the paragraph number is a best guess that must
    be checked against the official text before the dossier is submitted.
    """

    id: str  # e.g. "UN-R131 5.2.1"
    regulation: str  # id of the owning Regulation
    title: str
    text: str
    confirmed: bool = True


@dataclass(frozen=True)
class Regulation:
    id: str  # e.g. "UN-R131"
    title: str
    series: str = ""
    paragraphs: tuple[Paragraph, ...] = ()


@dataclass(frozen=True)
class Acceptance:
    """When a constraint counts as met over a Monte Carlo population.

    ``max_violation_rate`` 0 means the constraint must never be violated;
    ``confidence`` is the level of the two-sided Clopper-Pearson interval.
    """

    max_violation_rate: float = 0.0
    confidence: float = 0.95


# --- constraints (times in ns, other values SI) --------------------------------
# One module per kind in aebcheck.model.constraints (imported above, re-exported
# here for the requirement that carries one): LatencyConstraint,
# DecelerationConstraint, QuantityConstraint, DetectionConstraint; Constraint is
# their closed union.


@dataclass(frozen=True)
class Requirement:
    """One node of the ontology below the paragraphs.

    ``derives_from`` names parents: paragraph ids (for LREQ) or requirement ids.
    ECREQs and budgets carry a ``constraint`` on event-chain steps.
    """

    id: str
    level: Level
    title: str
    text: str
    derives_from: tuple[str, ...]
    constraint: Constraint | None = None
    acceptance: Acceptance = field(default_factory=Acceptance)
    rationale: str = ""


# --- event chains ---------------------------------------------------------------


@dataclass(frozen=True)
class Observation:
    """What a white-box step observes in the simulation.

    Either a function event (``function`` + ``event``; ``event`` is
    ``activation``, ``output`` or a behavior event such as ``warning``) or a
    scenario event (``function`` None, ``event`` such as ``object_in_range``).
    ``at`` picks the instant of a behavior event's job: its ``output`` (default)
    or its ``activation``.
    """

    event: str
    function: str | None = None
    at: Literal["output", "activation"] = "output"

    @property
    def key(self) -> str:
        """Stable textual form, e.g. ``"warning_assessment.warning@output"``."""
        owner = self.function if self.function is not None else "scenario"
        return f"{owner}.{self.event}@{self.at}"


@dataclass(frozen=True)
class Step:
    """A named event of a chain with its causal dependencies (``depends_on``)."""

    id: str
    chain: str
    description: str
    depends_on: tuple[str, ...] = ()
    observes: Observation | None = None  # white-box steps only


@dataclass(frozen=True)
class EventChain:
    """Steps plus a view. A white-box chain ``refines`` a black-box chain and maps
    each black-box step to the white-box step that realizes it (``realizes``:
    black-box step id -> white-box step id)."""

    id: str
    title: str
    view: Literal["black-box", "white-box"]
    steps: tuple[Step, ...]
    refines: str | None = None
    realizes: tuple[tuple[str, str], ...] = ()


# --- architecture ----------------------------------------------------------------


@dataclass(frozen=True)
class Fixed:
    """A fixed time, ns."""

    value_ns: int


@dataclass(frozen=True)
class UniformTime:
    """A time drawn uniformly from ``[min_ns, max_ns]`` (integer ns) per draw."""

    min_ns: int
    max_ns: int


TimeDistribution = Union[Fixed, UniformTime]


@dataclass(frozen=True)
class Periodic:
    """Activated at ``phase + k * period_ns``; ``phase`` fixed or uniformly random
    per run. ``UniformTime(0, period_ns - 1)`` is the case study's random phase."""

    period_ns: int
    phase: TimeDistribution
    kind: Literal["periodic"] = "periodic"


@dataclass(frozen=True)
class Triggered:
    """Activated each time a value arrives from one of its inputs."""

    kind: Literal["triggered"] = "triggered"


Activation = Union[Periodic, Triggered]


@dataclass(frozen=True)
class Component:
    id: str
    kind: Literal["sensor", "ecu", "actuation-ecu", "gateway"]
    title: str = ""


@dataclass(frozen=True)
class Link:
    """Communication between two components; values cross it after ``latency``."""

    id: str
    source: str  # component id
    target: str  # component id
    latency: TimeDistribution


@dataclass(frozen=True)
class Function:
    """A function allocated to a component, implemented by a registered behavior.

    ``params`` are normalised to SI (times as int ns; a list parameter as a tuple)
    by the behavior's declaration (:mod:`aebcheck.behaviors`).
    """

    id: str
    title: str
    component: str
    behavior: str
    params: Mapping[str, object]
    activation: Activation
    execution: TimeDistribution
    inputs: tuple[str, ...] = ()


# --- scenario, vehicle, simulation --------------------------------------------------


@dataclass(frozen=True)
class FixedValue:
    value: float


@dataclass(frozen=True)
class Uniform:
    min: float
    max: float


@dataclass(frozen=True)
class Normal:
    """Normal distribution, truncated to ``[min, max]`` when given (resampling)."""

    mean: float
    sd: float
    min: float | None = None
    max: float | None = None


@dataclass(frozen=True)
class Choice:
    values: tuple[float, ...]
    weights: tuple[float, ...] | None = None


ValueDistribution = Union[FixedValue, Uniform, Normal, Choice]


@dataclass(frozen=True)
class Scenario:
    """Ego at ``ego_speed`` (m/s, per-run draw) towards a stationary object."""

    ego_speed: ValueDistribution
    object_kind: Literal["stationary"] = "stationary"
    description: str = ""


@dataclass(frozen=True)
class Braking:
    """Two-phase braking profile: linear ramp to ``a_const`` over ``t_response``."""

    a_const: float  # m/s^2
    t_response_ns: int


@dataclass(frozen=True)
class Vehicle:
    braking: Braking


#: the largest seed (``simulation.seed``, ``--seed``) and run index (``replay --run``):
#: signed 64-bit integers, as numpy's run columns and every JSON reader hold them
MAX_SEED = MAX_RUN_INDEX = 2**63 - 1


@dataclass(frozen=True)
class Simulation:
    runs: int = 10_000
    seed: int = 0
    horizon_ns: int = 60 * 10**9


#: The engine processes at most this many events (heap entries) per run; one more
#: is an error naming the function that floods the queue, and validation rejects a
#: model whose periodic activations within the horizon alone exceed it
#: (``docs/semantics.md``, section 1, "Bounded work").
MAX_EVENTS_PER_RUN: int = 10_000_000


# --- the model -------------------------------------------------------------------------


@dataclass(frozen=True)
class Model:
    """A fully resolved model (after ``extends`` composition)."""

    format: int
    name: str
    title: str
    description: str
    regulations: tuple[Regulation, ...]
    requirements: tuple[Requirement, ...]
    chains: tuple[EventChain, ...]
    components: tuple[Component, ...]
    links: tuple[Link, ...]
    functions: tuple[Function, ...]
    scenario: Scenario
    vehicle: Vehicle
    simulation: Simulation
    source: str = ""  # path of the top-level file
    sha256: str = ""  # of the composed document's canonical JSON
    sources: tuple[str, ...] = ()  # every file read, base first
    #: the composed document as plain data (after ``extends`` and ``--set``):
    #: the snapshot that results.json carries so a dossier can be re-rendered
    document: Mapping[str, object] = field(default_factory=dict, compare=False, repr=False)
    #: where each scalar of ``document`` was written: JSON pointer -> ``"file:line"``,
    #: or the ``--set`` assignment that supplied it
    origins: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    # lookups ------------------------------------------------------------------
    def function(self, fid: str) -> Function:
        return next(f for f in self.functions if f.id == fid)

    def component(self, cid: str) -> Component:
        return next(c for c in self.components if c.id == cid)

    def chain(self, cid: str) -> EventChain:
        return next(c for c in self.chains if c.id == cid)

    def requirement(self, rid: str) -> Requirement:
        return next(r for r in self.requirements if r.id == rid)

    @property
    def steps(self) -> tuple[Step, ...]:
        return tuple(s for c in self.chains for s in c.steps)

    def step(self, sid: str) -> Step:
        return next(s for s in self.steps if s.id == sid)

    @property
    def paragraphs(self) -> tuple[Paragraph, ...]:
        return tuple(p for r in self.regulations for p in r.paragraphs)

    def realization(self, step_id: str) -> str:
        """The white-box step that realizes ``step_id`` (itself if white-box)."""
        for chain in self.chains:
            for bb, wb in chain.realizes:
                if bb == step_id:
                    return wb
        return step_id

    @property
    def constrained(self) -> tuple[Requirement, ...]:
        """Requirements with a constraint (ECREQs and budgets), in file order."""
        return tuple(r for r in self.requirements if r.constraint is not None)
