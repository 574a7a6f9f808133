"""Hypothesis strategies that mutate plain JSON-like data (a results.json, a model's
YAML tree): a value replaced by one of another type or by a hostile one, keys
deleted or added, lists truncated. Shared by the fuzz tests of the model layer
(``tests/model/test_model_fuzz.py``) and of ``aebcheck report`` (``tests/report/test_report_fuzz.py``)."""

from __future__ import annotations

import copy
from typing import Any

from hypothesis import strategies as st

#: strings that have broken something somewhere: control characters, surrogates,
#: path and markup tricks, quantities at the edges of their range
HOSTILE_TEXT = [
    "",
    " ",
    "\x00",
    "a\x1b[2Jb",
    "\x9b",
    "\ud800",
    "x\udfff",
    "\uffff",
    "\t",
    "two\nlines",
    "\r",
    "../../etc/passwd",
    "x/../../PWNED",
    "<script>alert(1)</script>",
    "```\n<img src=x onerror=alert(1)>",
    "0 ms",
    "-1 ms",
    "1 ns",
    "9e9 s",
    "1e300 s",
    "1e-12 m/s^2",
    "3e8 m/s",
    "0 Hz",
    "1e9 Hz",
    "random",
    "triggered",
    "NaN",
    "inf",
    "1e400",
    "\u202e",
    "A" * 300,
]
HOSTILE_NUMBERS = [
    0,
    -1,
    1,
    2**31,
    2**53 + 1,
    2**63 - 1,
    2**63,
    2**64,
    -(2**63) - 1,
    10**30,
    0.0,
    -0.0,
    0.5,
    1.0,
    1e-300,
    5e-324,
    1e15,
    1e16,
    1e308,
    -1e308,
    float("nan"),
    float("inf"),
    float("-inf"),
]

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(HOSTILE_NUMBERS),
    st.integers(),
    st.floats(),
    st.sampled_from(HOSTILE_TEXT),
    st.text(max_size=12),
)
json_values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(st.sampled_from(HOSTILE_TEXT[:8]) | st.text(max_size=6), inner, max_size=3),
    ),
    max_leaves=6,
)


def paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    """Every path (tuple of keys and indices) into ``data``, the root first."""
    out = [prefix]
    if isinstance(data, dict):
        for key, value in data.items():
            out += paths(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            out += paths(value, (*prefix, i))
    return out


def _resolve(data: Any, path: tuple) -> tuple[Any, Any] | None:
    """(container, key) of ``path`` in ``data``, or None if it no longer exists."""
    node = data
    for part in path[:-1]:
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            return None
    if (isinstance(node, dict) and path[-1] in node) or (
        isinstance(node, list) and isinstance(path[-1], int) and path[-1] < len(node)
    ):
        return node, path[-1]
    return None


def _like(value: Any) -> st.SearchStrategy:
    """A value of the same type as ``value`` (so that the schema lets it through)."""
    if isinstance(value, bool):
        return st.booleans()
    if isinstance(value, int):
        return st.integers(-2, 2**63 - 1) | st.sampled_from([0, 1, value - 1, value + 1])
    if isinstance(value, float):
        return st.floats(-1e15, 1e15) | st.floats(0, 1) | st.sampled_from([0.0, 1.0, value * 2, -value])
    if isinstance(value, str):
        return st.sampled_from(HOSTILE_TEXT) | st.text(max_size=8) | st.just(value[::-1])
    return json_values


@st.composite
def mutated(draw, base: Any, all_paths: list[tuple], max_mutations: int = 3) -> Any:
    """``base`` (deep-copied) with 1 to ``max_mutations`` mutations at paths of ``all_paths``."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, max_mutations))):
        path = draw(st.sampled_from(all_paths[1:]))
        where = _resolve(data, path)
        if where is None:
            continue
        container, key = where
        op = draw(st.sampled_from(["like", "other", "delete", "truncate", "add"]))
        old = container[key]
        if op == "like":
            container[key] = draw(_like(old))
        elif op == "other":
            container[key] = draw(json_values)
        elif op == "delete":
            del container[key]
        elif op == "truncate" and isinstance(old, list):
            del old[draw(st.integers(0, len(old))) :]
        elif op == "add" and isinstance(old, dict):
            old[draw(st.sampled_from(HOSTILE_TEXT) | st.text(max_size=6))] = draw(json_values)
        elif op == "add" and isinstance(old, list):
            old.insert(draw(st.integers(0, len(old))), draw(json_values if not old else _like(old[0])))
    return data
