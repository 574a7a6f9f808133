"""Quantity parsing: SI normalisation, exact integer nanoseconds, errors."""

from fractions import Fraction

import pytest

from aebcheck.model.units import UnitError, format_ns, parse_quantity, period_ns, si, time_ns


@pytest.mark.parametrize(
    "text, ns",
    [
        ("100 ms", 100_000_000),
        ("0.6 s", 600_000_000),
        ("450ms", 450_000_000),
        ("1 min", 60 * 10**9),
        ("10 us", 10_000),
        ("10 µs", 10_000),
        ("7 ns", 7),
        ("-5 ms", -5_000_000),
        ("1e-3 s", 1_000_000),
    ],
)
def test_time_to_integer_ns(text, ns):
    assert time_ns(text) == ns


@pytest.mark.parametrize(
    "text, ns",
    [
        ("10 Hz", 100_000_000),
        ("25 Hz", 40_000_000),
        ("100 Hz", 10_000_000),
        ("30 Hz", 33_333_333),
        ("1 kHz", 1_000_000),
        ("40 ms", 40_000_000),
    ],
)
def test_period_from_frequency_or_time(text, ns):
    assert period_ns(text) == ns


@pytest.mark.parametrize(
    "text, dim, value",
    [
        ("30 m/s", "speed", 30.0),
        ("108 km/h", "speed", 30.0),
        ("136.44 m", "length", 136.44),
        ("4 m/s^2", "acceleration", 4.0),
        ("4 m/s²", "acceleration", 4.0),
        ("1 g", "acceleration", 9.80665),
        ("1.5 km", "length", 1500.0),
        ("60 mph", "speed", 26.8224),
    ],
)
def test_si_values(text, dim, value):
    assert si(text, dim) == pytest.approx(value, rel=1e-12)


def test_exact_rational_value():
    assert parse_quantity("108 km/h", "speed").value == Fraction(30)


@pytest.mark.parametrize(
    "text, dim, fragment",
    [
        ("10 Hzz", "frequency", "unknown unit 'Hzz'"),
        ("100 m", "time", "'100 m' is a length, but a time"),
        ("100", "time", "has no unit"),
        (100, "time", "the number 100 needs a unit"),
        ("fast", "speed", "cannot read 'fast' as a quantity"),
        ("1e999 s", "time", "out of range"),
        (True, "time", "got bool"),
        (None, "time", "got NoneType"),
    ],
)
def test_errors(text, dim, fragment):
    with pytest.raises(UnitError, match=None) as exc:
        parse_quantity(text, dim)
    assert fragment in str(exc.value)


@pytest.mark.parametrize("text", ["0 Hz", "0 ms", "-10 Hz"])
def test_period_must_be_positive(text):
    with pytest.raises(UnitError, match="greater than zero"):
        period_ns(text)


@pytest.mark.parametrize(
    "ns, text",
    [(450_000_000, "450 ms"), (1_500_000_000, "1.5 s"), (0, "0 ns"), (10_000, "10 us"), (-310_000_000, "-310 ms")],
)
def test_format_ns(ns, text):
    assert format_ns(ns) == text
