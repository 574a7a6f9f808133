"""Binomial statistics against scipy (a test dependency only) and hand values."""

from __future__ import annotations

import math

import pytest
from scipy import special
from scipy.stats import beta

from aebcheck.analysis.stats import (
    _decides,
    beta_ppf,
    betainc,
    clopper_pearson,
    log_beta,
    runs_to_decide,
    verdict,
)

PARAMS = [
    (1, 1),
    (0.5, 0.5),
    (2, 3),
    (10, 10),
    (12, 400),
    (1, 9999),
    (5, 100_000),
    (2000, 98_001),
    (648, 9353),
    (98_001, 2000),
    (50_000, 50_001),
]


@pytest.mark.parametrize("a,b", PARAMS)
def test_log_beta_matches_exact_factorials_or_scipy(a, b):
    if float(a).is_integer() and float(b).is_integer() and a + b < 3000:
        from fractions import Fraction

        exact = math.log(
            Fraction(math.factorial(int(a) - 1) * math.factorial(int(b) - 1), math.factorial(int(a + b) - 1))
        )
        assert log_beta(a, b) == pytest.approx(exact, rel=1e-14, abs=1e-14)
    else:
        assert log_beta(a, b) == pytest.approx(special.betaln(a, b), rel=1e-11)


@pytest.mark.parametrize("a,b", PARAMS)
def test_betainc_matches_scipy(a, b):
    mean = a / (a + b)
    for x in (1e-6, mean * 0.9, mean, min(mean * 1.1, 0.999999), 0.5, 0.999):
        assert betainc(a, b, x) == pytest.approx(special.betainc(a, b, x), rel=1e-9, abs=1e-300)


def test_betainc_ends_and_bad_parameters():
    assert betainc(2, 3, 0.0) == 0.0 and betainc(2, 3, 1.0) == 1.0
    assert betainc(1, 1, 0.3) == pytest.approx(0.3, rel=1e-15)  # uniform CDF
    with pytest.raises(ValueError):
        betainc(0, 1, 0.5)


@pytest.mark.parametrize("a,b", PARAMS)
@pytest.mark.parametrize("p", [0.005, 0.025, 0.5, 0.975, 0.995])
def test_beta_ppf_matches_scipy(a, b, p):
    assert beta_ppf(p, a, b) == pytest.approx(beta.ppf(p, a, b), rel=1e-9)


def test_beta_ppf_ends_and_bad_probability():
    assert beta_ppf(0.0, 2, 3) == 0.0 and beta_ppf(1.0, 2, 3) == 1.0
    with pytest.raises(ValueError):
        beta_ppf(1.5, 2, 3)


def _scipy_cp(k, n, conf):
    alpha = 1 - conf
    lo = 0.0 if k == 0 else beta.ppf(alpha / 2, k, n - k + 1)
    hi = 1.0 if k == n else beta.ppf(1 - alpha / 2, k + 1, n - k)
    return lo, hi


@pytest.mark.parametrize(
    "k,n",
    [
        (0, 1),
        (1, 1),
        (0, 10),
        (1, 10),
        (5, 10),
        (10, 10),
        (0, 10_000),
        (34, 10_000),
        (648, 10_000),
        (9_999, 10_000),
        (2_000, 100_000),
        (100, 100_000),
    ],
)
@pytest.mark.parametrize("confidence", [0.9, 0.95, 0.99])
def test_clopper_pearson_matches_scipy(k, n, confidence):
    lo, hi = clopper_pearson(k, n, confidence)
    slo, shi = _scipy_cp(k, n, confidence)
    assert lo == pytest.approx(slo, rel=1e-9, abs=1e-300)
    assert hi == pytest.approx(shi, rel=1e-9)


def test_clopper_pearson_hand_values():
    # k = 0: upper solves (1 - p)^n = alpha/2
    assert clopper_pearson(0, 10, 0.95)[1] == pytest.approx(1 - 0.025 ** (1 / 10), rel=1e-13)
    # k = n: lower solves p^n = alpha/2
    assert clopper_pearson(10, 10, 0.95)[0] == pytest.approx(0.025 ** (1 / 10), rel=1e-13)
    assert clopper_pearson(0, 0, 0.95) == (0.0, 1.0)
    with pytest.raises(ValueError):
        clopper_pearson(3, 2, 0.95)
    with pytest.raises(ValueError):
        clopper_pearson(1, 2, 1.0)


def test_verdict_edges_on_the_limit():
    assert verdict(5, 100, (0.001, 0.01), 0.01) == "pass"  # upper == limit passes
    assert verdict(5, 100, (0.001, 0.0100001), 0.01) == "inconclusive"
    assert verdict(5, 100, (0.01, 0.2), 0.01) == "inconclusive"  # lower == limit does not fail
    assert verdict(5, 100, (0.0100001, 0.2), 0.01) == "fail"


def test_verdict_zero_tolerance():
    assert verdict(1, 10_000, clopper_pearson(1, 10_000, 0.95), 0.0) == "fail"
    assert verdict(0, 10_000, clopper_pearson(0, 10_000, 0.95), 0.0) == "pass"  # none observed
    assert verdict(0, 0, (0.0, 1.0), 0.0) == "inconclusive"


def test_runs_to_decide_zero_violations_closed_form():
    # at rate 0 the upper bound 1 - (alpha/2)^(1/N) reaches 1 % at N = ln(0.025)/ln(0.99)
    expected = math.ceil(math.log(0.025) / math.log(0.99))
    assert runs_to_decide(0, 100, 0.95, 0.01) == expected
    _lo, hi = clopper_pearson(0, expected, 0.95)
    assert hi <= 0.01 < clopper_pearson(0, expected - 1, 0.95)[1]


@pytest.mark.parametrize("k,n", [(95, 10_000), (105, 10_000), (8, 1000), (12, 1000)])
def test_runs_to_decide_is_the_first_deciding_population(k, n):
    m, conf = 0.01, 0.95
    interval = clopper_pearson(k, n, conf)
    assert verdict(k, n, interval, m) == "inconclusive"
    need = runs_to_decide(k, n, conf, m)
    assert need is not None and need > n
    rate = k / n
    kk = int(rate * need + 0.5)
    assert verdict(kk, need, clopper_pearson(kk, need, conf), m) != "inconclusive"
    assert not _decides(need - 1, rate, conf, m)


def test_runs_to_decide_undecidable():
    assert runs_to_decide(10, 1000, 0.95, 0.01) is None  # observed rate == limit
    assert runs_to_decide(0, 0, 0.95, 0.01) is None
