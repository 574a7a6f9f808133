"""``aebcheck report``: re-renders the dossier from results.json, exit codes."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.cli import app

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "report"))
from synthetic import synthetic_results

runner = CliRunner()


def test_report_renders_from_results_json(tmp_path):
    results = synthetic_results(runs=500)
    src = tmp_path / "results.json"
    src.write_text(results.to_json())
    out = tmp_path / "dossier"
    res = runner.invoke(app, ["report", str(src), "--out", str(out)])
    assert res.exit_code == 0, res.output
    for name in ("dossier.html", "dossier.md", "results.json", "junit.xml"):
        assert (out / name).is_file() and str(out / name) in res.output
    assert (out / "results.json").read_text() == src.read_text()
    res = runner.invoke(app, ["report", str(src), "--out", str(tmp_path / "j"), "--format", "junit"])
    assert res.exit_code == 0 and [p.name for p in (tmp_path / "j").iterdir()] == ["junit.xml"]


def test_bad_input_exits_2_without_traceback(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": 99}')
    for args in (
        ["report", str(bad), "--out", str(tmp_path / "o")],
        ["report", str(tmp_path / "missing.json"), "--out", str(tmp_path / "o")],
        ["report", str(bad), "--out", str(tmp_path / "o"), "--format", "pdf"],
    ):
        res = runner.invoke(app, args)
        assert res.exit_code == 2 and "Traceback" not in res.output and "error:" in res.output
    notjson = tmp_path / "x.json"
    notjson.write_bytes(b"\xff\xfe")
    res = runner.invoke(app, ["report", str(notjson), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert not (tmp_path / "o").exists()


def test_an_unwritable_output_directory_is_named_as_such(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    good = Path(__file__).resolve().parents[2] / "reports" / "aeb_highway_20hz" / "results.json"
    res = runner.invoke(app, ["report", str(good), "--out", str(blocker / "sub")])
    assert res.exit_code == 2 and "Traceback" not in res.output
    assert f"cannot write the dossier into {blocker / 'sub'}" in res.output and "cannot read" not in res.output


BASELINE_RESULTS = Path(__file__).resolve().parents[2] / "reports" / "aeb_highway_baseline" / "results.json"


def _at(data, ptr: str):
    """(container, key) of JSON pointer ``ptr`` (no escapes needed here)."""
    *parents, last = ptr.strip("/").split("/")
    for part in parents:
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data, int(last) if isinstance(data, list) else last


def _set(ptr: str, value):
    def mutate(data):
        container, key = _at(data, ptr)
        container[key] = value

    return mutate


def _delete(ptr: str):
    def mutate(data):
        container, key = _at(data, ptr)
        del container[key]

    return mutate


def _text(old: str, new: str):
    def mutate(text: str) -> str:
        assert old in text
        return text.replace(old, new, 1)

    return mutate


RATE = '"violation_rate": 0.0,'  # the first requirement's
#: (name, mutation of the data or (text) of the file, pointer named, message fragment)
HOSTILE_RESULTS = [
    (
        "rate-string",
        _set("/requirements/0/violation_rate", "abc"),
        "/requirements/0/violation_rate",
        "must be a number, not a string ('abc')",
    ),
    ("rate-1e308", _set("/requirements/0/violation_rate", 1e308), "/requirements/0/violation_rate", "at most 1"),
    ("rate-nan", _text(RATE, '"violation_rate": NaN,'), "/requirements/0/violation_rate", "NaN is not allowed"),
    (
        "rate-inf",
        _text(RATE, '"violation_rate": Infinity,'),
        "/requirements/0/violation_rate",
        "Infinity is not allowed",
    ),
    ("rate-1e400", _text(RATE, '"violation_rate": 1e400,'), "/requirements/0/violation_rate", "not a finite number"),
    ("runs-many", _set("/runs", "many"), "/runs", "must be an integer, not a string"),
    ("runs-float", _set("/runs", 10000.0), "/runs", "must be an integer"),
    ("runs-negative", _set("/requirements/0/runs", -1), "/requirements/0/runs", "at least 0"),
    ("seed-2^64", _set("/seed", 2**64), "/seed", "at most 9223372036854775807"),
    (
        "seed-5000-digits",
        _text('\n  "seed": 20251001,', '\n  "seed": ' + "9" * 5000 + ","),
        "/seed",
        "an integer of 5000 digits is too large",
    ),
    ("p50-string", _set("/requirements/0/summary/p50", "x"), "/requirements/0/summary/p50", "must be a number or null"),
    ("p50-1e308", _set("/requirements/0/summary/p50", 1e308), "/requirements/0/summary/p50", "at most 1e+15"),
    ("summary-half-null", _set("/requirements/0/summary/max", None), "/requirements/0/summary", "a statistic is null"),
    ("document-list", _set("/model/document", []), "/model/document", "must be an object, not an array"),
    (
        "document-functions-string",
        _set("/model/document/functions", "x"),
        "/model/document/functions",
        "the model snapshot: functions must be a mapping",
    ),
    (
        "document-missing-behavior",
        _delete("/model/document/functions/data_acquisition/behavior"),
        "/model/document/functions/data_acquisition",
        "missing key 'behavior'",
    ),
    (
        "document-bad-quantity",
        _set("/model/document/vehicle/braking/a_const", "fast"),
        "/model/document/vehicle/braking/a_const",
        "the model snapshot",
    ),
    (
        "document-cycle",
        _set("/model/document/chains/ec_black_box/steps/t0/depends_on", ["t4"]),
        "/model/document/chains/ec_black_box/steps/t0/depends_on",
        "the model snapshot: causal dependency cycle",
    ),
    ("edges-nan", _text('"edges": [', '"edges": [NaN, '), "/requirements/0/histogram/edges/0", "NaN is not allowed"),
    (
        "edges-short",
        _set("/requirements/2/histogram/edges", [400.0, 420.0]),
        "/requirements/2/histogram/edges",
        "2 edges for",
    ),
    (
        "edges-decreasing",
        lambda d: d["requirements"][2]["histogram"]["edges"].reverse(),
        "/requirements/2/histogram/edges",
        "edges must increase",
    ),
    (
        "counts-string",
        _set("/requirements/2/histogram/counts/0", "7"),
        "/requirements/2/histogram/counts/0",
        "must be an integer",
    ),
    ("interval-one", _set("/requirements/0/interval", [0.1]), "/requirements/0/interval", "at least 2 items, not 1"),
    (
        "interval-reversed",
        _set("/requirements/0/interval", [0.9, 0.1]),
        "/requirements/0/interval",
        "lower end 0.9 above",
    ),
    ("violations-above-runs", _set("/requirements/0/violations", 10**6), "/requirements/0/violations", "violations in"),
    ("analytic-junk", _set("/analytic", {"junk": True}), "/analytic", "missing keys 'format'"),
    ("analytic-list", _set("/analytic", [1, 2]), "/analytic", "must be an object or null"),
    ("analytic-constraint-number", _set("/analytic/constraints/0", 5), "/analytic/constraints/0", "must be an object"),
    (
        "analytic-probability-2",
        _set("/analytic/constraints/0/probability/value", 2),
        "/analytic/constraints/0/probability/value",
        "at most 1",
    ),
    ("crosscheck-empty", _set("/crosscheck", [{}]), "/crosscheck/0", "missing keys 'requirement'"),
    (
        "counterexample-window",
        _set("/counterexamples/0/window", [5, 5]),
        "/counterexamples/0/window",
        "must be before stop",
    ),
    (
        "counterexample-job-pair",
        _set("/counterexamples/0/lanes/0/jobs/0", [1, 2]),
        "/counterexamples/0/lanes/0/jobs/0",
        "at least 3 items",
    ),
    (
        "counterexample-unknown-function",
        _set("/counterexamples/0/lanes/0/function", "nobody"),
        "/counterexamples/0/lanes/0/function",
        "'nobody' is not a function of the model snapshot",
    ),
    (
        "requirement-unknown",
        _set("/requirements/0/id", "x/../../../../tmp/PWNED"),
        "/requirements/0/id",
        "is not a requirement of the model snapshot",
    ),
    ("title-null", _set("/requirements/0/title", None), "/requirements/0/title", "must be a string, not null"),
    (
        "title-nul-esc",
        _set("/requirements/0/title", "a\x00b\x1b[2J"),
        "/requirements/0/title",
        "control character U+0000 (NUL) at character 2",
    ),
    ("title-surrogate", _text('"title": "', '"title": "\\ud800'), "/model/title", "lone surrogate U+D800"),
    ("key-escape", _set("/model/overrides", {"a\x1b[2J": "1"}), "/model/overrides", "key 'a\\x1b[2J'"),
    ("verdict-maybe", _set("/requirements/0/verdict", "maybe"), "/requirements/0/verdict", "must be one of"),
    ("unknown-key", _set("/requirements/0/surprise", 1), "/requirements/0", "unknown key 'surprise'"),
    ("format-true", _set("/format", True), "", "not a results.json of format 1 (format: True)"),
    (
        "deep-nesting",
        _text('"analytic": ', '"analytic": ' + "[" * 100_000 + "]" * 100_000 + ', "x": '),
        "",
        "nested too deeply",
    ),
]


@pytest.mark.parametrize(
    "mutate, ptr, fragment", [case[1:] for case in HOSTILE_RESULTS], ids=[case[0] for case in HOSTILE_RESULTS]
)
def test_hostile_results_exit_2_naming_the_json_pointer(tmp_path, mutate, ptr, fragment):
    """15 of 40 such files printed a traceback (exit 1); every one is now exit 2 with the pointer."""
    text = BASELINE_RESULTS.read_text(encoding="utf-8")
    if mutate.__name__ == "mutate" and mutate.__code__.co_varnames[0] == "text":
        text = mutate(text)
    else:
        data = json.loads(text)
        mutate(data)
        text = json.dumps(data, indent=2)  # ASCII: a lone surrogate is written as its escape
    src = tmp_path / "results.json"
    src.write_text(text, encoding="utf-8")
    res = runner.invoke(app, ["report", str(src), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output and "malformed" not in res.output
    prefix = f"error: {src}: {ptr + ': ' if ptr else ''}"
    assert any(line.startswith(prefix) and fragment in line for line in res.stderr.splitlines()), res.stderr
    assert not any(c in res.stderr for c in "\x00\x1b\ud800")
    assert not (tmp_path / "out").exists()
