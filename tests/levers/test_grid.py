"""--vary values, ranges with units (exact rational stepping) and grids."""

from fractions import Fraction

import pytest

from aebcheck.levers.grid import (
    LeverError,
    Value,
    decimal_text,
    format_value,
    grid,
    parse_lever,
    parse_range,
    parse_value,
)

FREQ = "functions.data_acquisition.activation.periodic.frequency"


def texts(values):
    return [v.text for v in values]


def test_range_with_units_is_exact_and_inclusive():
    values = parse_range("10Hz..30Hz:2.5Hz")
    assert texts(values) == ["10 Hz", "12.5 Hz", "15 Hz", "17.5 Hz", "20 Hz", "22.5 Hz", "25 Hz", "27.5 Hz", "30 Hz"]
    assert [v.si for v in values] == [Fraction(10) + Fraction(5, 2) * k for k in range(9)]
    assert {v.dimension for v in values} == {"frequency"}


def test_range_end_only_when_a_step_lands_on_it():
    assert texts(parse_range("10Hz..20Hz:3Hz")) == ["10 Hz", "13 Hz", "16 Hz", "19 Hz"]


def test_decimal_steps_do_not_drift():
    # 0.1 is not a binary fraction: float stepping would give 0.30000000000000004 and miss 1.0
    values = parse_range("0 s..1 s:0.1 s")
    assert len(values) == 11
    assert values[3].text == "0.3 s" and values[-1].text == "1 s"
    assert values[-1].si == 1


def test_range_mixed_units_and_descending():
    values = parse_range("100 ms..0.2 s:50 ms")
    assert texts(values) == ["100 ms", "150 ms", "200 ms"]
    assert texts(parse_range("30Hz..20Hz:-5Hz")) == ["30 Hz", "25 Hz", "20 Hz"]


def test_range_of_plain_numbers():
    assert texts(parse_range("0.1..0.3:0.1")) == ["0.1", "0.2", "0.3"]


@pytest.mark.parametrize(
    "text, message",
    [
        ("10Hz..30Hz", "LO..HI:STEP"),
        ("10Hz..30Hz:0Hz", "must not be zero"),
        ("10Hz..30Hz:-1Hz", "never reaches"),
        ("10Hz..30Hz:1ms", "same dimension"),
        ("10Hz..30m:1Hz", "same dimension"),
        ("0Hz..1000Hz:0.5Hz", "at most"),
        ("foo..bar:1", "not a number"),
    ],
)
def test_bad_ranges(text, message):
    with pytest.raises(LeverError, match=message):
        parse_range(text)


def test_parse_value_kinds():
    assert parse_value("12.5Hz") == Value("12.5Hz", Fraction(25, 2), "frequency")
    assert parse_value(" 0.2 ") == Value("0.2", Fraction(1, 5), "number")
    assert parse_value("random") == Value("random", None, None)
    assert parse_value("108 km/h").si == 30


def test_decimal_text_and_format():
    assert decimal_text(Fraction(25, 2)) == "12.5"
    assert decimal_text(Fraction(-1, 8)) == "-0.125"
    assert decimal_text(Fraction(1, 3)) is None
    # km/h steps on an m/s start: shown in the first unit that is exact
    assert format_value(Fraction(125, 18), [("m/s", Fraction(1)), ("km/h", Fraction(5, 18))]) == "25 km/h"


def test_parse_lever_list_and_ranges():
    lever = parse_lever(f"{FREQ}=10Hz,12.5Hz..17.5Hz:2.5Hz,20Hz")
    assert lever.path == FREQ
    assert texts(lever.values) == ["10Hz", "12.5 Hz", "15 Hz", "17.5 Hz", "20Hz"]
    assert lever.numeric and lever.dimension == "frequency" and lever.unit == "Hz"
    assert not parse_lever("a.b=random,0 ms").numeric


@pytest.mark.parametrize(
    "spec, message",
    [
        ("nofrequency", "PATH=V1"),
        ("=10Hz", "PATH=V1"),
        ("a..b=1", "dotted model path"),
        (f"{FREQ}=10Hz,,20Hz", "empty value"),
        (f"{FREQ}=10Hz,10 Hz", "repeats"),
        (f"{FREQ}=10Hz,5Hz..15Hz:5Hz", "repeats"),
    ],
)
def test_bad_levers(spec, message):
    with pytest.raises(LeverError, match=message):
        parse_lever(spec)


def test_grid_every_combination_first_lever_slowest():
    a = parse_lever("a.x=1,2")
    b = parse_lever("b.y=10 ms,20 ms,30 ms")
    configs = grid([a, b])
    assert len(configs) == 6
    assert [c.index for c in configs] == list(range(6))
    assert configs[0].overrides == {"a.x": "1", "b.y": "10 ms"}
    assert configs[2].overrides == {"a.x": "1", "b.y": "30 ms"}
    assert configs[3].overrides == {"a.x": "2", "b.y": "10 ms"}
    assert configs[5].label == "a.x=2, b.y=30 ms"


def test_grid_refuses_duplicates_nesting_and_empty():
    with pytest.raises(LeverError, match="more than once"):
        grid([parse_lever("a.x=1"), parse_lever("a.x=2")])
    with pytest.raises(LeverError, match="contains"):
        grid([parse_lever("a=1"), parse_lever("a.x=2")])
    with pytest.raises(LeverError, match="at least one"):
        grid([])
