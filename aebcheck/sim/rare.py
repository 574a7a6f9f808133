"""Importance sampling of the runs' random inputs: the behaviors' Bernoulli draws, the phases and
the execution times (``run --rare``; derivation and assumptions: docs/statistics.md, "Importance sampling").

A behavior draws its random successes with ``uniforms().bernoulli(p)`` (the built-in sensor:
one detection draw per sample). Under a :class:`Tilt`, a draw of probability ``0 < p < 1``
succeeds with the biased probability ``q = sigmoid(logit(p) - theta_b)`` instead, ``theta_b``
the tilt of the bin of ``p`` (an exponential tilt of the Bernoulli family, one natural
parameter per bin), and the run's log likelihood ratio (nominal over biased) gains
``log(p/q)`` for a success, ``log((1-p)/(1-q))`` for a failure. Only the draws up to and
including a stream's first success are biased; later ones are nominal (weight 1): a
sequential change of measure, valid since each draw's biased law depends only on the draws
before it. A random phase is drawn from :data:`PHASE_BINS` equal parts of its range with the tilt's
probabilities (uniform within a part; :class:`PhaseDraws`), its likelihood ratio joining the
run's. A random execution time drawn in the requirement's window (:class:`ExecutionDraws`:
after its ``from`` step, before its ``to`` step, the first :data:`WINDOW_JOBS` jobs of each
stream) follows the tilt's law (uniform: :data:`PHASE_BINS` parts as a phase; empirical: its
own categorical weights), from a stream of its own (purpose :data:`TILTED_EXECUTION`); the
nominal stream still draws the job's value, so every job outside the window takes exactly
the plain Monte Carlo's. Every other random number of the run is drawn as in the plain Monte
Carlo.

A **defensive mixture** (Hesterberg 1995; ``alpha > 0``, the final runs of ``run --rare``)
draws each run from ``alpha p + (1 - alpha) q``: run ``i`` is *nominal* when the uniform of
stream (purpose :data:`MIXTURE`, 0) is below ``alpha``. A nominal run draws every value as the
plain Monte Carlo does, and each tilted draw site accounts the same factor ``p/q`` of the
drawn value under the tilt's law (the same sequential rules: the first success, the window,
the first :data:`WINDOW_JOBS` jobs), so that every run carries ``L = log(p/q)`` of its draws
and weighs ``W = 1 / (alpha + (1 - alpha) e^-L) <= 1/alpha`` (:meth:`WeightedBatch.weights`).

The biased runs use the seed ``seed + stage * 2^64`` (stage >= 1), whose Philox key
(``SeedSequence``) differs from that of every model seed (< 2^63): they are independent of
the plain Monte Carlo's runs, and, run ``i`` depending only on ``(seed, stage, i, tilt, alpha)``,
bit-identical for any executor, worker count or chunking.
"""

from __future__ import annotations

import bisect
import concurrent.futures as cf
import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aebcheck.limits import available_cores
from aebcheck.model import resources as res
from aebcheck.model import types as t
from aebcheck.sim import draws, interrupt
from aebcheck.sim.cores import LOAD_EXECUTION
from aebcheck.sim.engine import Engine
from aebcheck.sim.montecarlo import chunk_batch, chunk_bounds, ignore_sigint
from aebcheck.sim.plan import Plan
from aebcheck.sim.resplan import RunnablePlan
from aebcheck.sim.run import plan_for
from aebcheck.sim.trace import NEVER, Batch

#: the stages' seeds lie above every model seed (at most 2^63 - 1)
STAGE = 1 << 64


def stage_seed(seed: int, stage: int) -> int:
    """The seed of the biased runs of ``stage`` (>= 1)."""
    return seed + stage * STAGE


#: a random phase's range is cut into this many parts, each drawn with its own probability
PHASE_BINS = 8
#: the jobs of each execution-time stream biased per run: the first ones in the window
WINDOW_JOBS = 4
#: the stream purpose of the biased execution times (index ``purpose << 32 | index`` of the
#: nominal stream; the purposes below 8 are the simulation's: sim/draws.py, sim/cores.py,
#: sim/timeline.py)
TILTED_EXECUTION = 8
#: the stream purpose of the defensive mixture's choice of a run's component (index 0, one
#: uniform per run: nominal when below ``alpha``)
MIXTURE = 9
#: a :class:`Window`'s ``start`` for a window open from the run's start, ``stop`` for one
#: that never closes
OPEN = -1


@dataclass(frozen=True)
class Window:
    """Where a requirement's execution times are biased (:meth:`ExecutionDraws.draw`): a
    job drawn at instant ``at`` is in the window when the white-box column ``stop`` (its
    ``to`` step) holds no instant yet and either the column ``start`` (its ``from`` step)
    holds one at or before ``at``, or the job is of function ``starter`` (the one whose
    event the ``from`` step observes), ``start`` is still empty and every column of
    ``enabled`` (the ``from`` step's dependencies) holds an instant at or before ``at``:
    the job may be the one that makes the ``from`` step (a job's time is drawn before its
    events are recorded)."""

    start: int = OPEN
    stop: int = OPEN
    starter: int = -1
    enabled: tuple[int, ...] = ()

    def __contains__(self, job: tuple[int, list[int], int]) -> bool:
        """Whether ``(f, times, at)`` is in the window (``f`` -1 for a load runnable)."""
        f, times, at = job
        if self.stop != OPEN and times[self.stop] != NEVER:
            return False  # the last step is recorded: no later job changes it
        if self.start == OPEN or 0 <= times[self.start] <= at:
            return True
        return f == self.starter >= 0 and times[self.start] == NEVER and all(0 <= times[c] <= at for c in self.enabled)


@dataclass(frozen=True)
class Tilt:
    """Per bin ``[edges[b], edges[b+1])`` of the nominal probability ``p``, the tilt
    ``thetas[b]`` of its log-odds (positive: fewer successes). ``edges`` run from 0 to 1.
    ``phases``: per random phase of the plan (in its order), the probabilities of the
    :data:`PHASE_BINS` equal parts of its range (none: every phase uniform).
    ``executions``: per execution-time stream ``(purpose, index)`` biased in the window, its
    law: the :data:`PHASE_BINS` parts' probabilities of a uniform time, one probability per
    value of an empirical one (none: nothing biased), in the requirement's ``window``."""

    edges: tuple[float, ...]
    thetas: tuple[float, ...]
    phases: tuple[tuple[float, ...], ...] = ()
    executions: tuple[tuple[tuple[int, int], tuple[float, ...]], ...] = ()
    window: Window = Window()

    def __post_init__(self) -> None:
        if len(self.edges) != len(self.thetas) + 1 or self.edges[0] != 0.0 or self.edges[-1] != 1.0:
            raise ValueError("a tilt needs edges 0 .. 1 and one theta per bin")
        if any(len(w) != PHASE_BINS or abs(sum(w) - 1.0) > 1e-9 or min(w) <= 0 for w in self.phases):
            raise ValueError(f"a phase's tilt needs {PHASE_BINS} positive probabilities summing to 1")
        if any(abs(sum(w) - 1.0) > 1e-9 or min(w) < 0 for _, w in self.executions):
            raise ValueError("an execution time's tilt needs probabilities summing to 1")

    def bin(self, p: float) -> int:
        return min(bisect.bisect_right(self.edges, p) - 1, len(self.thetas) - 1)

    def biased(self, p: float) -> float:
        """``q = sigmoid(logit(p) - theta) = p / (p + (1 - p) e^theta)``; ``p`` itself
        untilted (so that a nominal tilt draws exactly the plain Monte Carlo's successes)."""
        theta = self.thetas[self.bin(p)]
        return p if theta == 0.0 else p / (p + (1.0 - p) * math.exp(theta))


#: ten bins of width 0.1; :data:`NOMINAL` biases nothing
EDGES = tuple(k / 10 for k in range(11))
NOMINAL = Tilt(EDGES, (0.0,) * 10)


class TiltedBlock:
    """A stream's uniforms (:class:`draws.UniformBlock`) whose Bernoulli draws follow the
    tilt until the first success; it keeps the log likelihood ratio and the biased draws
    ``(p, success)`` (what the cross-entropy update needs). ``nominal``: the draws succeed
    with ``p`` (the plain Monte Carlo's outcome), the same draws accounted under the tilt."""

    __slots__ = ("_active", "_block", "_nominal", "_tilt", "drawn", "log_weight")

    def __init__(self, block: draws.UniformBlock, tilt: Tilt, nominal: bool = False):
        self._block, self._tilt, self._active, self._nominal = block, tilt, True, nominal
        self.log_weight = 0.0
        self.drawn: list[tuple[float, bool]] = []

    def next(self) -> float:
        return self._block.next()

    def bernoulli(self, p: float) -> bool:
        u = self._block.next()
        if not (self._active and 0.0 < p < 1.0):
            return u < p
        q = self._tilt.biased(p)
        hit = u < (p if self._nominal else q)
        self.log_weight += math.log(p / q) if hit else math.log1p(-p) - math.log1p(-q)
        self.drawn.append((p, hit))
        self._active = not hit
        return hit


class TiltedStream(draws.Stream):
    """A behavior's stream whose uniforms are a :class:`TiltedBlock`, kept in ``sink``
    (``nominal``: :class:`TiltedBlock`)."""

    __slots__ = ("nominal", "sink", "tilt")

    def __init__(
        self,
        seed: int,
        run: int,
        purpose: int,
        index: int,
        head: list[float] | None,
        tilt: Tilt,
        sink: list[TiltedBlock],
        nominal: bool = False,
    ):
        super().__init__(seed, run, purpose, index, head)
        self.tilt, self.sink, self.nominal = tilt, sink, nominal

    def uniforms(self) -> TiltedBlock:  # type: ignore[override]  # the same protocol, biased
        block = TiltedBlock(draws.UniformBlock(self), self.tilt, self.nominal)
        self.sink.append(block)
        return block


def phase_part(lo: int, hi: int, b: int) -> tuple[int, int]:
    """``[start, stop)`` (ns) of part ``b`` of the phase range ``[lo, hi]``."""
    width = hi - lo + 1
    return lo + b * width // PHASE_BINS, lo + (b + 1) * width // PHASE_BINS


def part_of(lo: int, hi: int, value: int) -> int:
    """The part of ``[lo, hi]`` that holds ``value``."""
    b = min(PHASE_BINS - 1, (value - lo) * PHASE_BINS // (hi - lo + 1))
    while value < phase_part(lo, hi, b)[0]:
        b -= 1
    while value >= phase_part(lo, hi, b)[1]:
        b += 1
    return b


def part_factor(weights: tuple[float, ...], lo: int, hi: int, b: int) -> float:
    """The log factor of the likelihood ratio of an instant of part ``b`` of ``[lo, hi]``
    drawn with part probabilities ``weights``: ``log(n_b / (width w_b))`` (nominal
    ``1/width`` over biased ``w_b / n_b`` per instant, ``n_b`` the part's instants); infinite
    for a part of probability 0 (only a nominal draw lands there)."""
    start, stop = phase_part(lo, hi, b)
    return math.log((stop - start) / ((hi - lo + 1) * weights[b])) if weights[b] > 0 else math.inf


def draw_part(weights: tuple[float, ...], lo: int, hi: int, word: int) -> tuple[int, int, float]:
    """``(value, part, log factor)``: an instant of ``[lo, hi]`` from the 64-bit ``word``,
    part ``b`` with probability ``weights[b]`` and uniform within it; the factor of the
    likelihood ratio: :func:`part_factor`."""
    u, b, below = word / 18446744073709551616.0, 0, 0.0  # 2^64
    while b < PHASE_BINS - 1 and u >= below + weights[b]:
        below += weights[b]
        b += 1
    start, stop = phase_part(lo, hi, b)
    within = min(max((u - below) / weights[b], 0.0), 1.0)
    value = min(stop - 1, start + int(within * (stop - start)))
    return value, b, part_factor(weights, lo, hi, b)


class PhaseDraws:
    """A run's random phases under ``tilt``: part ``b`` of phase ``j`` with probability
    ``tilt.phases[j][b]``, uniform within it (from the same 64-bit word as the plain
    Monte Carlo's multiply-shift); keeps the log likelihood ratio
    ``sum_j log(n_b / (width w_b))`` (nominal ``1/width`` over biased ``w_b / n_b`` per
    instant, ``n_b`` the part's instants) and each phase's part. ``nominal``: every phase
    uniform (the plain Monte Carlo's multiply-shift), its part's factor accounted all the same."""

    __slots__ = ("log_weight", "nominal", "parts", "tilt")

    def __init__(self, tilt: Tilt, nominal: bool = False):
        self.tilt, self.log_weight, self.nominal = tilt, 0.0, nominal
        self.parts: list[int] = []

    def __call__(self, random_phases: tuple[tuple[int, int, int], ...], words: list[int]) -> list[int]:
        out = []
        for j, ((_, lo, hi), word) in enumerate(zip(random_phases, words, strict=True)):
            if j >= len(self.tilt.phases):  # uniform, as in the plain Monte Carlo
                value = draws.phase_from_word(word, lo, hi)
                out.append(value)
                self.parts.append(part_of(lo, hi, value))
                continue
            if self.nominal:
                value = draws.phase_from_word(word, lo, hi)
                b = part_of(lo, hi, value)
                log_factor = part_factor(self.tilt.phases[j], lo, hi, b)
            else:
                value, b, log_factor = draw_part(self.tilt.phases[j], lo, hi, word)
            out.append(value)
            self.log_weight += log_factor
            self.parts.append(b)
        return out


#: an execution-time stream: ``(purpose, index)`` of its nominal stream
StreamKey = tuple[int, int]


def _biasable(e: res.ExecutionTime) -> bool:
    """Random with something to bias: an empirical time, or a uniform one of at least
    :data:`PHASE_BINS` instants (a narrower one has empty parts)."""
    if isinstance(e, res.Empirical):
        return sum(1 for w in e.weights if w > 0) > 1
    return isinstance(e, t.UniformTime) and e.max_ns - e.min_ns + 1 >= PHASE_BINS


def execution_streams(plan: Plan) -> tuple[tuple[StreamKey, res.ExecutionTime, str], ...]:
    """The random execution times of ``plan`` as ``(stream key, distribution, name)``: the
    functions the engine runs (stream ``(EXECUTION, f)``), then the runnables of tasks on
    cores (a function's, or a load runnable's ``(LOAD_EXECUTION, load)``), model order."""
    rp = plan.resources
    scheduled = rp.scheduled if rp is not None else frozenset()
    out: list[tuple[StreamKey, res.ExecutionTime, str]] = [
        ((draws.EXECUTION, f), fn.execution, fn.id)
        for f, fn in enumerate(plan.functions)
        if f not in scheduled and plan.fixed_exec[f] is None and _biasable(fn.execution)
    ]
    for task in rp.tasks if rp is not None else ():
        for rn in task.runnables:
            if _biasable(rn.execution):
                key = (draws.EXECUTION, rn.function) if rn.function >= 0 else (LOAD_EXECUTION, rn.load)
                out.append((key, rn.execution, plan.functions[rn.function].id if rn.function >= 0 else rn.id))
    return tuple(out)


def nominal_law(e: res.ExecutionTime) -> tuple[float, ...]:
    """The law of :class:`Tilt.executions` that is ``e`` itself: uniform parts, or an
    empirical time's normalised weights."""
    if isinstance(e, res.Empirical):
        total = sum(e.weights)
        return tuple(w / total for w in e.weights)
    return (1.0 / PHASE_BINS,) * PHASE_BINS


def window_of(model: t.Model, from_step: str | None, to_step: str | None) -> Window | None:
    """The :class:`Window` of a requirement on ``from_step`` .. ``to_step`` (None: from the
    run's start, never closed); None when ``from_step`` has no realization (never occurs)."""
    plan = plan_for(model)

    def column(step: str) -> int:
        return plan.step_source[plan.step_ids.index(step)]

    stop = OPEN if to_step is None else max(column(to_step), OPEN)
    if from_step is None:
        return Window(OPEN, stop)
    start = column(from_step)
    if start < 0:
        return None
    white = model.step(model.realization(from_step))
    observed = white.observes.function if white.observes is not None else None
    functions = [fn.id for fn in plan.functions]
    starter = functions.index(observed) if observed in functions else -1
    enabled = tuple(column(d) for d in white.depends_on)
    return Window(start, stop, starter, tuple(c for c in enabled if c >= 0))


def _categorical(law: tuple[float, ...], word: int) -> int:
    """The category of ``law`` for the 64-bit ``word`` (never one of probability 0)."""
    u, below, last = word / 18446744073709551616.0, 0.0, 0  # 2^64
    for i, q in enumerate(law):
        if q > 0.0:
            below += q
            last = i
            if u < below:
                return i
    return last


class ExecutionDraws:
    """A run's execution times under ``tilt``: a job's time is biased when it is drawn in the
    tilt's :class:`Window` (at the job's activation, or the runnable's start) and is one of
    the first :data:`WINDOW_JOBS` of its stream so drawn; its value comes from stream
    ``(TILTED_EXECUTION, purpose << 32 | index)`` (word ``k`` for the ``k``-th biased job)
    with the tilt's law, after the nominal stream has drawn the job's plain value (so every
    other job keeps the plain Monte Carlo's). Keeps the log likelihood ratio (uniform:
    ``log(n_b / (N w_b))``, :func:`draw_part`; empirical: ``log(p_i / q_i)``) and each biased
    draw's ``(slot, category)`` (slot: its index in ``tilt.executions``). ``nominal``: the
    biased jobs keep the plain value, its factor under the tilt's law accounted all the same
    (uniform: its part's; empirical: :func:`empirical_factor`)."""

    __slots__ = ("cats", "counts", "laws", "log_weight", "nominal", "run", "seed", "slots", "window", "words")

    def __init__(self, tilt: Tilt, plan: Plan, seed: int, run: int, nominal: bool = False):
        self.nominal = nominal
        dists = {key: dist for key, dist, _ in execution_streams(plan)}
        self.laws = {key: (s, dists[key], law) for s, (key, law) in enumerate(tilt.executions) if key in dists}
        self.window, self.seed, self.run = tilt.window, seed, run
        self.log_weight = 0.0
        self.slots: list[int] = []
        self.cats: list[int] = []
        self.counts: dict[StreamKey, int] = {}
        self.words: dict[StreamKey, list[int]] = {}

    def install(self, engine: Engine) -> None:
        """Bias ``engine``'s execution times (:func:`aebcheck.sim.run.run_row`'s hook)."""
        nominal, laws = engine.exec_time, self.laws

        def exec_time(f: int) -> int:
            value = nominal(f)
            key = (draws.EXECUTION, f)
            return value if key not in laws else self.draw(key, f, value, engine.times, engine.job_t)

        engine.exec_time = exec_time
        nominal_of = getattr(engine, "exec_of", None)  # a model with resources: its runnables
        if nominal_of is not None:

            def exec_of(rn: RunnablePlan, t_now: int) -> int:
                value = nominal_of(rn, t_now)
                key = (draws.EXECUTION, rn.function) if rn.function >= 0 else (LOAD_EXECUTION, rn.load)
                return value if key not in laws else self.draw(key, rn.function, value, engine.times, t_now)

            setattr(engine, "exec_of", exec_of)  # noqa: B010 - a ResourceEngine's slot

    def draw(self, key: StreamKey, f: int, value: int, times: list[int], at: int) -> int:
        """The execution time of a job of stream ``key`` (of function ``f``, -1 for a load
        runnable) drawn at ``at`` (ns) whose plain value is ``value``, given the run's
        recorded step columns ``times``."""
        if (f, times, at) not in self.window:
            return value
        k = self.counts.get(key, 0)
        if k >= WINDOW_JOBS:
            return value
        self.counts[key] = k + 1
        slot, dist, law = self.laws[key]
        if self.nominal:  # the plain value, weighed under the tilt's law
            if isinstance(dist, res.Empirical):
                cat = dist.values_ns.index(value)
                self.log_weight += empirical_factor(dist, law, value)
            else:
                assert isinstance(dist, t.UniformTime)
                cat = part_of(dist.min_ns, dist.max_ns, value)
                self.log_weight += part_factor(law, dist.min_ns, dist.max_ns, cat)
            self.slots.append(slot)
            self.cats.append(cat)
            return value
        words = self.words.get(key)
        if words is None:
            bits = draws.bits(self.seed, self.run, TILTED_EXECUTION, key[0] << 32 | key[1])
            words = self.words[key] = bits.random_raw(WINDOW_JOBS).tolist()
        if isinstance(dist, res.Empirical):
            cat = _categorical(law, words[k])
            value = dist.values_ns[cat]
            self.log_weight += empirical_factor(dist, law, value)
        else:
            assert isinstance(dist, t.UniformTime)
            value, cat, log_factor = draw_part(law, dist.min_ns, dist.max_ns, words[k])
            self.log_weight += log_factor
        self.slots.append(slot)
        self.cats.append(cat)
        return value


def empirical_factor(dist: res.Empirical, law: tuple[float, ...], value: int) -> float:
    """The log factor ``log(p(v) / q(v))`` of an empirical time's value ``v``: its nominal
    probability over its probability under ``law`` (each summed over the values equal to
    ``v``, so that a nominal draw, which shows only the value, is weighed as a biased one);
    infinite when ``law`` never draws it."""
    p = sum(w for v, w in zip(dist.values_ns, dist.weights, strict=True) if v == value) / sum(dist.weights)
    q = sum(x for v, x in zip(dist.values_ns, law, strict=True) if v == value)
    return math.log(p / q) if q > 0 else math.inf


def mixture_nominal(seed: int, run: int, alpha: float) -> bool:
    """Whether run ``run`` of ``seed`` is drawn from the nominal component of the defensive
    mixture of share ``alpha``: the uniform ``(w >> 11) 2^-53`` of the first word of stream
    ``(MIXTURE, 0)`` is below ``alpha``."""
    return alpha > 0.0 and (int(draws.bits(seed, run, MIXTURE).random_raw()) >> 11) * 2.0**-53 < alpha


@dataclass(frozen=True)
class WeightedBatch:
    """Biased runs: the :class:`Batch`, per run its log likelihood ratio, its biased
    draws flattened (``p``, ``hit``; those of run ``k`` at ``offsets[k]:offsets[k+1]``),
    the part of each random phase (``parts``, runs x phases) and its biased execution
    times flattened (``exec_slot``, ``exec_cat``: :class:`ExecutionDraws`; those of run
    ``k`` at ``exec_offsets[k]:exec_offsets[k+1]``). ``log_weight`` is ``L = log(p/q)``
    under the tilt's law ``q`` for every run; ``nominal``: the runs drawn from the nominal
    component of the defensive mixture of share ``alpha`` (0: none, every run tilted)."""

    batch: Batch
    log_weight: np.ndarray
    p: np.ndarray
    hit: np.ndarray
    offsets: np.ndarray
    parts: np.ndarray
    exec_slot: np.ndarray
    exec_cat: np.ndarray
    exec_offsets: np.ndarray
    nominal: np.ndarray
    alpha: float = 0.0

    def weights(self) -> np.ndarray:
        """Each run's likelihood ratio against the law it was drawn from: ``e^L`` under the
        tilt (``alpha`` 0), else under the defensive mixture ``alpha p + (1 - alpha) q``
        (Hesterberg 1995): ``W = p / (alpha p + (1 - alpha) q) = 1 / (alpha + (1 - alpha)
        e^-L)``, at most ``1/alpha``, whichever component drew the run."""
        if self.alpha == 0.0:
            log_w = self.log_weight
        else:
            log_w = -np.logaddexp(math.log(self.alpha), math.log1p(-self.alpha) - self.log_weight)
        return np.asarray(np.exp(log_w), dtype=np.float64)

    @classmethod
    def concat(cls, parts: list[WeightedBatch]) -> WeightedBatch:
        """Parts in run order (chunks are collected in submission order)."""

        def offsets(of: list[np.ndarray], sizes: list[int]) -> np.ndarray:
            starts = np.cumsum([0, *sizes[:-1]])
            return np.concatenate([[0]] + [x[1:] + s for x, s in zip(of, starts, strict=True)]).astype(np.int64)

        return cls(
            Batch.concat([x.batch for x in parts]),
            np.concatenate([x.log_weight for x in parts]),
            np.concatenate([x.p for x in parts]),
            np.concatenate([x.hit for x in parts]),
            offsets([x.offsets for x in parts], [len(x.p) for x in parts]),
            np.concatenate([x.parts for x in parts]),
            np.concatenate([x.exec_slot for x in parts]),
            np.concatenate([x.exec_cat for x in parts]),
            offsets([x.exec_offsets for x in parts], [len(x.exec_slot) for x in parts]),
            np.concatenate([x.nominal for x in parts]),
            parts[0].alpha if parts else 0.0,
        )


def simulate_tilted_chunk(
    model: t.Model, seed: int, start: int, stop: int, tilt: Tilt, alpha: float = 0.0
) -> WeightedBatch:
    """Runs ``start .. stop - 1`` of ``seed`` under ``tilt``, or under the defensive mixture
    of nominal share ``alpha`` (> 0; :func:`mixture_nominal`) (picklable, for any executor)."""
    sinks: list[list[TiltedBlock]] = [[] for _ in range(stop - start)]
    nominal = [mixture_nominal(seed, i, alpha) for i in range(start, stop)]

    def factory(k: int) -> Callable[..., draws.Stream]:
        def stream(seed: int, run: int, purpose: int, index: int, head: list[float] | None) -> draws.Stream:
            return TiltedStream(seed, run, purpose, index, head, tilt, sinks[k], nominal[k])

        return stream

    plan = plan_for(model)
    phases = [PhaseDraws(tilt, nominal[k]) for k in range(stop - start)]
    execs = [ExecutionDraws(tilt, plan, seed, i, nominal[i - start]) for i in range(start, stop)]
    hook = (lambda k: execs[k].install) if tilt.executions else None  # none: the draws of before
    batch = chunk_batch(model, seed, start, stop, factory, phases.__getitem__, hook)
    drawn = [[d for block in sink for d in block.drawn] for sink in sinks]
    n_phases = len(plan.random_phases)
    return WeightedBatch(
        batch,
        np.array(
            [
                sum(b.log_weight for b in sink) + ph.log_weight + ex.log_weight
                for sink, ph, ex in zip(sinks, phases, execs, strict=True)
            ]
        ),
        np.array([p for run in drawn for p, _ in run], dtype=np.float64),
        np.array([h for run in drawn for _, h in run], dtype=bool),
        np.cumsum([0] + [len(run) for run in drawn]).astype(np.int64),
        np.array([ph.parts for ph in phases], dtype=np.int64).reshape(stop - start, n_phases),
        np.array([s for ex in execs for s in ex.slots], dtype=np.int64),
        np.array([c for ex in execs for c in ex.cats], dtype=np.int64),
        np.cumsum([0] + [len(ex.slots) for ex in execs]).astype(np.int64),
        np.array(nominal, dtype=bool),
        alpha,
    )


def simulate_tilted(
    model: t.Model,
    runs: int,
    seed: int,
    tilt: Tilt,
    *,
    executor: cf.Executor | None = None,
    jobs: int | None = None,
    chunk_size: int | None = None,
    alpha: float = 0.0,
) -> WeightedBatch:
    """Runs ``0 .. runs - 1`` of ``seed`` under ``tilt`` (``alpha`` > 0: under the defensive
    mixture of that nominal share), in chunks on ``executor`` (None: inline for ``jobs`` 1,
    else a local pool of ``jobs`` workers, default the available cores, as
    :func:`aebcheck.sim.simulate`); the same arrays for any."""
    jobs = jobs or (None if executor is not None else available_cores())
    bounds = list(chunk_bounds(runs, 0, jobs or 1, chunk_size))
    model = dataclasses.replace(model, document={}, origins={})  # the workers need neither
    if executor is None and jobs == 1:
        parts = []
        for a, b in bounds:
            interrupt.checkpoint()
            parts.append(simulate_tilted_chunk(model, seed, a, b, tilt, alpha))
        return WeightedBatch.concat(parts)
    own = cf.ProcessPoolExecutor(max_workers=jobs, initializer=ignore_sigint) if executor is None else None
    pool = own if own is not None else executor
    assert pool is not None
    try:
        futures = [pool.submit(simulate_tilted_chunk, model, seed, a, b, tilt, alpha) for a, b in bounds]
        return WeightedBatch.concat([f.result() for f in futures])
    finally:
        if own is not None:
            own.shutdown(wait=True, cancel_futures=True)
