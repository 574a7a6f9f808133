"""Per-run randomness: counter-based streams keyed by (seed, run index, purpose).

Every random number of run ``i`` comes from Philox4x64-10 (Salmon et al., SC'11;
numpy's ``Philox``), a keyed bijection on 256-bit counters:

* key: the 128 bits ``SeedSequence(seed).generate_state(2, uint64)`` (the same
  for every run; SeedSequence hashes a seed of any size);
* stream ``(purpose, index)`` of run ``i``: the counters ``(k, i, purpose, index)``
  for ``k = 1, 2, ...``; block ``k`` gives words ``4(k-1) .. 4(k-1) + 3``. That is
  exactly ``numpy.random.Philox(key=key, counter=[0, i, purpose, index])``.

So a run's numbers depend only on ``(seed, i)``, never on which worker ran it,
in which chunk, or how many runs there are; streams of distinct (run, purpose,
index) never share a counter. Purposes:

==============  =====================================  ================================
purpose, index  what                                   draws, in order
==============  =====================================  ================================
``0, 0``        phases                                 one word per periodic function
                                                       with a random phase, model order
``1, f``        behavior of function ``f`` (model      the sensor's uniforms (one per
                order)                                 sample with p > 0)
``2, 0``        scenario                               the ego speed ``v0``
``3, f``        execution times of function ``f``      one per job with an effect
``4, l``        latency of link ``l`` (model order)    one per value crossing the link
==============  =====================================  ================================

A uniform double is ``(w >> 11) 2^-53`` (bit-identical to ``Generator.random()``);
a phase on ``[lo, hi]`` is ``lo + floor(w (hi - lo + 1) / 2^64)`` (multiply-shift,
relative bias below ``(hi - lo + 1) / 2^64``, about 5e-12 for a 100 ms period).
Creating a numpy bit generator costs ~7 us, so :func:`prefetch` computes the
hot streams' first words for a whole chunk of runs in one vectorised pass
(:func:`philox_blocks`, tested bit-identical to numpy's ``Philox``); later words
come from a numpy ``Philox`` created on demand at the right counter.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import numpy.typing as npt

from aebcheck.model import types as t

PHASES, BEHAVIOR, SCENARIO, EXECUTION, LATENCY = 0, 1, 2, 3, 4
_U64 = np.uint64
_M0, _M1 = _U64(0xD2E7470EE14C6C93), _U64(0xCA5A826395121157)  # Philox4x64 multipliers
_W0, _W1 = 0x9E3779B97F4A7C15, 0xBB67AE8584CAA73B  # Weyl key increments
_MASK32, _S32 = _U64(0xFFFFFFFF), _U64(32)
_DOUBLE = 1.0 / 9007199254740992.0  # 2^-53


@lru_cache(maxsize=64)
def key(seed: int) -> tuple[int, int]:
    """The 128-bit Philox key of ``seed`` (two 64-bit words)."""
    k0, k1 = np.random.SeedSequence(seed).generate_state(2, np.uint64).tolist()
    return k0, k1


def bits(seed: int, run_index: int, purpose: int, index: int = 0, block: int = 0) -> np.random.Philox:
    """The bit generator of stream ``(purpose, index)`` of run ``run_index``, positioned
    at word ``4 block``."""
    return np.random.Philox(
        key=np.array(key(seed), dtype=_U64), counter=np.array([block, run_index, purpose, index], dtype=_U64)
    )


def stream(seed: int, run_index: int, purpose: int, index: int = 0) -> np.random.Generator:
    """A ``Generator`` over stream ``(purpose, index)`` of run ``run_index``."""
    return np.random.Generator(bits(seed, run_index, purpose, index))


def _mulhilo(a: np.ndarray, m: np.uint64) -> tuple[np.ndarray, np.ndarray]:
    """High and low 64 bits of ``a * m`` (uint64 arrays wrap; the high half from 32-bit limbs)."""
    a_hi, a_lo = a >> _S32, a & _MASK32
    m_hi, m_lo = m >> _S32, m & _MASK32
    lh, hl = a_lo * m_hi, a_hi * m_lo
    mid = ((a_lo * m_lo) >> _S32) + (lh & _MASK32) + (hl & _MASK32)
    return a_hi * m_hi + (lh >> _S32) + (hl >> _S32) + (mid >> _S32), a * m


def philox_blocks(seed: int, c0: npt.ArrayLike, c1: npt.ArrayLike, c2: npt.ArrayLike, c3: npt.ArrayLike) -> np.ndarray:
    """Philox4x64-10 of the counters ``(c0, c1, c2, c3)`` (broadcast uint64 arrays)
    under :func:`key`; returns shape ``(..., 4)``: the block's four words."""
    x = [np.array(np.broadcast_to(c, np.broadcast(c0, c1, c2, c3).shape), dtype=_U64) for c in (c0, c1, c2, c3)]
    k0, k1 = key(seed)
    with np.errstate(over="ignore"):
        for r in range(10):
            hi0, lo0 = _mulhilo(x[0], _M0)
            hi1, lo1 = _mulhilo(x[2], _M1)
            x = [
                hi1 ^ x[1] ^ _U64((k0 + r * _W0) & 0xFFFFFFFFFFFFFFFF),
                lo1,
                hi0 ^ x[3] ^ _U64((k1 + r * _W1) & 0xFFFFFFFFFFFFFFFF),
                lo0,
            ]
    return np.stack(x, axis=-1)


def words(seed: int, runs: np.ndarray, purpose: int, index: int, n: int) -> np.ndarray:
    """Words ``0 .. n - 1`` (``n`` a multiple of 4) of stream ``(purpose, index)`` of
    each run in ``runs``: shape ``(len(runs), n)``."""
    blocks = np.arange(1, n // 4 + 1, dtype=_U64)
    out = philox_blocks(seed, blocks[None, :], np.asarray(runs, dtype=_U64)[:, None], _U64(purpose), _U64(index))
    return out.reshape(len(runs), n)


#: the hot draws of a chunk of runs: per run its phase words (None without random
#: phases), and per function its prefetched uniforms per run (:func:`prefetch`)
Prefetched = tuple[list[list[int]] | None, dict[int, list[list[float]]]]


def prefetch(seed: int, start: int, stop: int, n_phases: int, uniform_streams: dict[int, int]) -> Prefetched:
    """The hot draws of runs ``start .. stop - 1`` in one pass: ``(phases, heads)`` with
    ``phases[k]`` the phase words of run ``start + k`` (a list of ``n_phases`` ints;
    None without random phases) and ``heads[f][k]`` its first ``uniform_streams[f]``
    uniforms of behavior ``f`` (a list of floats; the count a multiple of 4)."""
    runs = np.arange(start, stop, dtype=_U64)
    phases = words(seed, runs, PHASES, 0, -(-n_phases // 4) * 4)[:, :n_phases].tolist() if n_phases else None
    heads = {
        f: ((words(seed, runs, BEHAVIOR, f, n) >> _U64(11)).astype(np.float64) * _DOUBLE).tolist()
        for f, n in uniform_streams.items()
    }
    return phases, heads


class Stream:
    """Stream ``(purpose, index)`` of one run, created on first use; ``head`` holds
    its first uniforms when prefetched (``len(head)`` a multiple of 4)."""

    __slots__ = ("head", "index", "purpose", "run", "seed")

    def __init__(self, seed: int, run: int, purpose: int, index: int = 0, head: list[float] | None = None):
        self.seed, self.run, self.purpose, self.index, self.head = seed, run, purpose, index, head

    def bits(self, block: int = 0) -> np.random.Philox:
        return bits(self.seed, self.run, self.purpose, self.index, block)

    def uniforms(self) -> UniformBlock:
        """Its uniform doubles on [0, 1), in order (what a behavior draws)."""
        return UniformBlock(self)


class UniformBlock:
    """Uniform doubles on [0, 1) of one stream: its prefetched head, then words from
    a bit generator created at the next counter, ``size`` at a time. Each double
    consumes one word in order, so the sequence is that of ``Generator.random``."""

    __slots__ = ("_buf", "_k", "_rng", "_size", "_stream")

    def __init__(self, source: Stream, size: int = 16):
        self._stream, self._size = source, size
        self._rng: np.random.Philox | None = None
        self._buf, self._k = source.head or [], 0

    def next(self) -> float:
        k = self._k
        if k == len(self._buf):
            if self._rng is None:
                self._rng = self._stream.bits(len(self._buf) // 4)
            self._buf = [(w >> 11) * _DOUBLE for w in self._rng.random_raw(self._size).tolist()]
            k = 0
        self._k = k + 1
        return self._buf[k]

    def bernoulli(self, p: float) -> bool:
        """A Bernoulli draw of success probability ``p``: ``next() < p`` (one uniform).
        Importance sampling (:mod:`aebcheck.sim.rare`) biases exactly these draws (its
        own block class, chosen when the stream is made: this one has no tilt to check)."""
        k = self._k
        if k == len(self._buf):  # a new block: next() fetches it
            return self.next() < p
        self._k = k + 1  # next(), inline: the sensor draws once per sample
        return self._buf[k] < p


def phase_from_word(word: int, lo: int, hi: int) -> int:
    """A phase on ``[lo, hi]`` (ns) from a raw 64-bit word, by multiply-shift."""
    return lo + ((word * (hi - lo + 1)) >> 64)


def draw_time(dist: t.TimeDistribution, rng: np.random.Generator | None) -> int:
    """An integer-ns instant or duration from ``dist`` (``rng`` unused when fixed)."""
    if isinstance(dist, t.Fixed):
        return dist.value_ns
    if rng is None:
        raise ValueError("a random time needs a stream")
    return int(rng.integers(dist.min_ns, dist.max_ns, endpoint=True))


def draw_value(dist: t.ValueDistribution, rng: np.random.Generator | None) -> float:
    """A scalar from a scenario distribution (``rng`` unused when fixed); a truncated
    normal resamples until in range."""
    if isinstance(dist, t.FixedValue):
        return float(dist.value)
    if rng is None:
        raise ValueError("a random value needs a stream")
    if isinstance(dist, t.Uniform):
        return float(rng.uniform(dist.min, dist.max))
    if isinstance(dist, t.Normal):
        lo = -np.inf if dist.min is None else dist.min
        hi = np.inf if dist.max is None else dist.max
        for _ in range(10_000):
            x = float(rng.normal(dist.mean, dist.sd))
            if lo <= x <= hi:
                return x
        raise ValueError(f"normal({dist.mean}, {dist.sd}) truncated to [{lo}, {hi}] has (almost) no mass")
    weights = None
    if dist.weights is not None:
        w = np.asarray(dist.weights, dtype=float)
        weights = w / w.sum()
    return float(dist.values[int(rng.choice(len(dist.values), p=weights))])


def is_random(dist: object) -> bool:
    return not isinstance(dist, (t.Fixed, t.FixedValue))
