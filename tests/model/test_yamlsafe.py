"""Safe YAML reading: plain data, marks, bounds."""

import time

import pytest

from aebcheck.model.problems import ModelError
from aebcheck.model.yamlsafe import MAX_NODES, parse_text


def problems(text: str) -> list[str]:
    with pytest.raises(ModelError) as exc:
        parse_text(text, "m.yaml")
    return [str(p) for p in exc.value.problems]


def test_plain_data_and_marks():
    tree = parse_text("a: 1\nb:\n  - x\n  - {c: 2.5, d: true, e: null}\nno: 2020-01-01\n", "m.yaml")
    assert tree.data == {"a": 1, "b": ["x", {"c": 2.5, "d": True, "e": None}], "no": "2020-01-01"}
    assert (tree.marks["/b/1/c"].line, tree.marks["/b/1/c"].col) == (4, 9)
    assert (tree.keymarks["/b/1/c"].line, tree.keymarks["/b/1/c"].col) == (4, 6)
    assert tree.mark("/b/1/zzz").line == 4  # falls back to the nearest ancestor


def test_keys_stay_text_under_yaml_1_1():
    assert parse_text("on: 1\nyes: 2\n1: 3\n", "m.yaml").data == {"on": 1, "yes": 2, "1": 3}


def test_all_duplicate_keys_reported():
    assert problems("a: 1\nb: 2\na: 3\nb: 4\n") == [
        "m.yaml:3:1: error: duplicate key 'a' (first at line 1) (at /a)",
        "m.yaml:4:1: error: duplicate key 'b' (first at line 2) (at /b)"]


def test_aliases_expand_within_bounds():
    assert parse_text("a: &x [1, 2]\nb: *x\n", "m.yaml").data == {"a": [1, 2], "b": [1, 2]}


def test_alias_bomb_stops_fast():
    text = "a: &a [" + ", ".join(["x"] * 10) + "]\n"
    for i in range(1, 9):
        text += f"l{i}: &l{i} [" + ", ".join([f"*{'a' if i == 1 else f'l{i - 1}'}"] * 10) + "]\n"
    start = time.monotonic()
    (msg,) = problems(text)
    assert time.monotonic() - start < 2
    assert f"more than {MAX_NODES} nodes through its aliases" in msg


@pytest.mark.parametrize("head", ["a: [", "["])
def test_too_many_nodes_stop_while_composing_and_do_not_blame_aliases(head):
    # the file goes on past the limit and ends in a syntax error: refused at the limit,
    # before the parser reaches the end (nothing is composed beyond MAX_NODES nodes)
    (msg,) = problems(head + "1," * (MAX_NODES + 10) + " ]]]\n")
    assert f"more than {MAX_NODES} nodes: too large for a model" in msg
    assert "alias" not in msg and "invalid YAML" not in msg and "mapping" not in msg


@pytest.mark.parametrize("text, fragment", [
    ("a: !!binary aGVsbG8=\n", "unsupported YAML tag 'tag:yaml.org,2002:binary'"),
    ("a: !custom 1\n", "unsupported YAML tag '!custom'"),
    ("base: &b {x: 1}\nc:\n  <<: *b\n", "merge keys ('<<') are not supported"),
    ("? [a, b]\n: 1\n", "a key must be a plain value"),
    ("a: 0x7fffffffffffffffff\n", "is too large"),
    ("a: -.inf\n", "numbers must be finite"),
    ("a: [1, 2\n", "invalid YAML"),
    ("a: *nothing\n", "found undefined alias"),
    ("a: 1\n---\nb: 2\n", "more than one YAML document"),
])
def test_refusals(text, fragment):
    (msg,) = problems(text)
    assert fragment in msg and msg.startswith("m.yaml:")


def test_non_mapping_value_parse_for_overrides():
    assert parse_text("[a, b]", "--set x", require_mapping=False).data == ["a", "b"]
    assert parse_text("20 Hz", "--set x", require_mapping=False).data == "20 Hz"
    assert parse_text("", "--set x", require_mapping=False).data is None
