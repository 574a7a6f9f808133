"""Binomial statistics of a Monte Carlo population: pure functions, no scipy.

A run violates a constraint or not, so the number of violations ``k`` in ``n``
runs is binomial. :func:`clopper_pearson` gives the exact two-sided interval of
the violation rate; :func:`verdict` compares it with the acceptance;
:func:`runs_to_decide` says how many runs would settle an inconclusive verdict
if the observed rate held. Semantics in ``docs/statistics.md``.

The regularized incomplete beta function is evaluated with the continued
fraction of Numerical Recipes (modified Lentz), the beta quantile by bisection,
which is slow but monotone and always converges.
"""

from __future__ import annotations

import math
from typing import Literal

Verdict = Literal["pass", "fail", "inconclusive"]

_EPS = 1e-16  # continued-fraction convergence (relative)
_TINY = 1e-300  # Lentz's guard against division by zero
_MAX_ITER = 1_000_000
#: above this many runs a verdict counts as undecidable at the observed rate
MAX_RUNS_TO_DECIDE = 10**9


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of ``I_x(a, b)`` (converges fast for ``x < (a+1)/(a+b+2)``)."""
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > _TINY else _TINY)
    h = d
    for m in range(1, _MAX_ITER):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > _TINY else _TINY)
        c = 1.0 + aa / c
        c = c if abs(c) > _TINY else _TINY
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > _TINY else _TINY)
        c = 1.0 + aa / c
        c = c if abs(c) > _TINY else _TINY
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < _EPS:
            return h
    raise ArithmeticError(f"incomplete beta did not converge for a={a}, b={b}, x={x}")  # pragma: no cover


def _stirling_correction(x: float) -> float:
    """``lgamma(x) - ((x - 1/2) ln x - x + ln sqrt(2 pi))`` for ``x >= 10``
    (Stirling series; truncation error below 1e-15)."""
    inv, inv2 = 1.0 / x, 1.0 / (x * x)
    return inv * (
        1 / 12 - inv2 * (1 / 360 - inv2 * (1 / 1260 - inv2 * (1 / 1680 - inv2 * (1 / 1188 - inv2 * 691 / 360360))))
    )


def log_beta(a: float, b: float) -> float:
    """``ln B(a, b)``, without the cancellation of three large ``lgamma`` terms
    (the arrangement of R's ``lbeta``), so that populations of 10^5 runs keep
    about 13 significant digits."""
    p, q = min(a, b), max(a, b)
    if p >= 10.0:
        corr = _stirling_correction(p) + _stirling_correction(q) - _stirling_correction(p + q)
        return (
            -0.5 * math.log(q)
            + 0.5 * math.log(2 * math.pi)
            + corr
            + (p - 0.5) * math.log(p / (p + q))
            + q * math.log1p(-p / (p + q))
        )
    if q >= 10.0:
        corr = _stirling_correction(q) - _stirling_correction(p + q)
        return math.lgamma(p) + corr + p - p * math.log(p + q) + (q - 0.5) * math.log1p(-p / (p + q))
    return math.lgamma(p) + math.lgamma(q) - math.lgamma(p + q)


def betainc(a: float, b: float, x: float) -> float:
    """Regularized incomplete beta ``I_x(a, b)``: the CDF of Beta(a, b) at ``x``.

    ``a, b > 0``; ``x`` is clipped to [0, 1].
    """
    if a <= 0 or b <= 0:
        raise ValueError(f"beta parameters must be positive, got a={a}, b={b}")
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = a * math.log(x) + b * math.log1p(-x) - log_beta(a, b)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(log_front) * _betacf(a, b, x) / a
    return 1.0 - math.exp(log_front) * _betacf(b, a, 1.0 - x) / b


def beta_ppf(p: float, a: float, b: float) -> float:
    """Quantile of Beta(a, b): the ``x`` with ``I_x(a, b) = p`` (bisection to
    the resolution of a double)."""
    if not 0.0 <= p <= 1.0:
        raise ValueError(f"probability must be in [0, 1], got {p}")
    if p == 0.0:
        return 0.0
    if p == 1.0:
        return 1.0
    lo, hi = 0.0, 1.0
    while True:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:  # no double strictly between: converged
            return mid
        if betainc(a, b, mid) < p:
            lo = mid
        else:
            hi = mid


def clopper_pearson(k: int, n: int, confidence: float) -> tuple[float, float]:
    """Exact two-sided interval ``(lower, upper)`` of a binomial rate.

    ``lower = B^-1(alpha/2; k, n-k+1)`` (0 when ``k = 0``),
    ``upper = B^-1(1-alpha/2; k+1, n-k)`` (1 when ``k = n``), ``alpha = 1 - confidence``.
    With no runs the interval is the whole [0, 1].
    """
    if not 0 <= k <= n:
        raise ValueError(f"need 0 <= k <= n, got k={k}, n={n}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    if n == 0:
        return 0.0, 1.0
    alpha = 1.0 - confidence
    lower = 0.0 if k == 0 else beta_ppf(alpha / 2.0, k, n - k + 1)
    upper = 1.0 if k == n else beta_ppf(1.0 - alpha / 2.0, k + 1, n - k)
    return lower, upper


def verdict(k: int, n: int, interval: tuple[float, float], max_violation_rate: float) -> Verdict:
    """``pass`` if the upper bound <= ``max_violation_rate``, ``fail`` if the lower
    bound exceeds it, ``inconclusive`` otherwise.

    Zero tolerance (``max_violation_rate == 0``): any violation fails (the lower
    bound is then > 0), and no violation in ``n > 0`` runs passes, since no
    finite population can push the upper bound to 0 (the interval still says
    which rate the evidence cannot exclude).
    """
    lower, upper = interval
    if max_violation_rate <= 0.0:
        return "fail" if k > 0 else ("pass" if n > 0 else "inconclusive")
    if upper <= max_violation_rate:
        return "pass"
    if lower > max_violation_rate:
        return "fail"
    return "inconclusive"


def _decides(n: int, rate: float, confidence: float, max_violation_rate: float) -> bool:
    """Would ``n`` runs at ``rate`` give a pass/fail verdict? One CDF evaluation:
    ``upper <= m  <=>  I_m(k+1, n-k) >= 1-alpha/2`` and
    ``lower > m  <=>  I_m(k, n-k+1) < alpha/2``."""
    k = min(n, int(rate * n + 0.5))
    half = (1.0 - confidence) / 2.0
    if rate < max_violation_rate:
        return k < n and betainc(k + 1, n - k, max_violation_rate) >= 1.0 - half
    return k > 0 and betainc(k, n - k + 1, max_violation_rate) < half


def runs_to_decide(k: int, n: int, confidence: float, max_violation_rate: float) -> int | None:
    """About the smallest number of runs that would decide the verdict if the
    observed rate ``k/n`` held (violations scaled to ``round(k/n * N)``).

    None when it cannot be decided that way: the observed rate equals the
    limit, or more than :data:`MAX_RUNS_TO_DECIDE` runs would be needed.
    """
    if n <= 0 or max_violation_rate <= 0.0:
        return None
    rate = k / n
    if rate == max_violation_rate:
        return None
    hi = max(n, 1)
    while not _decides(hi, rate, confidence, max_violation_rate):
        if hi > MAX_RUNS_TO_DECIDE:
            return None
        hi *= 2
    lo = max(hi // 2, n)  # _decides(lo) is false (or lo == n, which was not decided)
    while hi - lo > 1:  # the decision is monotone in N up to the rounding of k
        mid = (lo + hi) // 2
        if _decides(mid, rate, confidence, max_violation_rate):
            hi = mid
        else:
            lo = mid
    return hi
