"""Numerical building blocks of the exact probabilities (pure, numpy).

- :class:`Sampler` and :func:`no_detection`: ``F(c)``, the probability that a
  periodic sampler with a uniform phase has no successful sample at a relative
  time ``<= c`` (time 0 is t0, the object at r_max).
- :func:`uniform_sum_cdf`: CDF of a sum of independent uniform waits.
- :func:`piecewise_gauss`: Gauss-Legendre on the pieces between breakpoints.

Times here are float seconds relative to t0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations

import numpy as np

from aebcheck.behaviors.declaration import DetectionProfile


@dataclass(frozen=True)
class Sampler:
    """A periodic sensor approaching a stationary object at constant speed ``v``.

    A sample at relative time ``x`` (phase ``sigma`` uniform on ``[0, period)``,
    samples at ``sigma + k period``) sees the distance ``r_max - v x`` (``r_max``
    the profile's maximum range) and succeeds with the profile's probability,
    independently of every other sample. The profile must have a certain range
    ``r_g`` (detection certain at or inside it).
    """

    period: float  # s
    v: float  # m/s
    profile: DetectionProfile

    def __post_init__(self) -> None:
        if self.profile.certain_range is None:
            raise ValueError("the exact integration needs a range of certain detection")

    @property
    def x_g(self) -> float:
        """Relative time at which the object reaches r_g (detection certain)."""
        return (self.profile.max_range - self.certain) / self.v

    @property
    def certain(self) -> float:
        d = self.profile.certain_range
        assert d is not None  # checked on construction
        return d

    def kink_times(self) -> tuple[float, ...]:
        """Relative times at which a sample sees a kink of the probability."""
        return tuple((self.profile.max_range - d) / self.v for d in self.profile.kinks)


def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1.0) / 2.0, w / 2.0  # on [0, 1]


def no_detection(s: Sampler, c: np.ndarray, n: int = 32) -> np.ndarray:
    """``F(c) = (1/T) int_0^T prod_{k >= 0, sigma + kT <= c} (1 - p(sigma + kT)) dsigma``.

    For fixed ``c`` the integrand is smooth except where a sample crosses ``c``
    (``sigma = c mod T``, where the number of factors changes) and where one
    crosses a kink of the probability (``x_g`` for the truncated exponential), so
    ``[0, T)`` is split there into pieces (three for one kink), each integrated
    with ``n``-point Gauss-Legendre. ``F = 1`` for ``c < 0`` and ``F = 0`` for
    ``c >= x_g + T``.
    """
    c = np.atleast_1d(np.asarray(c, dtype=float))
    out = np.empty_like(c)
    T = s.period
    nodes, weights = _gauss(n)
    kmax = int(math.ceil(max(float(c.max()), 0.0) / T)) + 2
    ks = np.arange(kmax) * T
    kinks = s.kink_times()
    for lo in range(0, c.size, 512):  # chunks bound the memory of the 4-d arrays
        cc = c[lo:lo + 512]
        rc = np.where(cc >= 0, np.mod(cc, T), 0.0)
        b = np.sort(np.stack([rc, *(np.full_like(cc, math.fmod(xk, T)) for xk in kinks)], axis=1), axis=1)
        edges = np.concatenate([np.zeros((cc.size, 1)), b, np.full((cc.size, 1), T)], axis=1)
        width = np.diff(edges, axis=1)  # (m, pieces)
        sigma = edges[:, :-1, None] + width[:, :, None] * nodes[None, None, :]  # (m, pieces, n)
        x = sigma[..., None] + ks  # (m, pieces, n, k)
        p = s.profile.probability(s.profile.max_range - s.v * x)
        factor = np.where(x <= cc[:, None, None, None], 1.0 - p, 1.0)
        integrand = factor.prod(axis=-1)
        val = (integrand * weights).sum(axis=-1) * width
        out[lo:lo + 512] = np.where(cc < 0, 1.0, val.sum(axis=-1) / T)
    return out


def no_detection_kinks(s: Sampler, lo: float, hi: float) -> list[float]:
    """Values of ``c`` in ``(lo, hi)`` where ``F`` has a kink: multiples of the
    period, and each kink time (``x_g``) plus multiples of it."""
    T = s.period
    pts = []
    for base in (0.0, *s.kink_times()):
        k0 = math.floor((lo - base) / T)
        for k in range(k0, k0 + int((hi - lo) / T) + 3):
            c = base + k * T
            if lo < c < hi and c >= 0.0:
                pts.append(c)
    return pts


def uniform_sum_cdf(z: np.ndarray, widths: tuple[float, ...]) -> np.ndarray:
    """``P(sum_i U_i <= z)`` for independent ``U_i ~ Uniform[0, w_i)``.

    Inclusion-exclusion: ``(1 / (m! prod w)) sum_S (-1)^|S| (z - sum_S w)_+^m``;
    a step at 0 for no waits. Meant for a few waits of comparable width.
    """
    z = np.asarray(z, dtype=float)
    ws = [w for w in widths if w > 0]
    m = len(ws)
    if m == 0:
        return (z >= 0).astype(float)
    total = np.zeros_like(z)
    for r in range(m + 1):
        for sub in combinations(ws, r):
            total += (-1) ** r * np.clip(z - sum(sub), 0.0, None) ** m
    return np.clip(total / (math.factorial(m) * math.prod(ws)), 0.0, 1.0)


def piecewise_gauss(f, lo: float, hi: float, breaks: list[float], n: int) -> float:
    """``int_lo^hi f`` (``f`` vectorised), ``n``-point Gauss-Legendre per piece between
    the sorted, de-duplicated ``breaks`` inside ``(lo, hi)``."""
    pts = sorted({lo, hi, *(b for b in breaks if lo < b < hi)})
    nodes, weights = _gauss(n)
    a = np.array(pts[:-1])
    w = np.diff(pts)
    keep = w > 1e-15 * max(1.0, abs(hi))
    a, w = a[keep], w[keep]
    u = (a[:, None] + w[:, None] * nodes[None, :]).ravel()
    vals = np.asarray(f(u), dtype=float).reshape(a.size, n)
    return float(((vals * weights).sum(axis=1) * w).sum())
