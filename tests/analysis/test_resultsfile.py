"""Reading results.json within bounds (aebcheck.analysis.resultsfile): size, depth, values."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.analysis import Results, ResultsError
from aebcheck.analysis import resultsfile as rf
from aebcheck.cli import app
from aebcheck.files import FileRefused

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = ROOT / "reports" / "aeb_highway_20hz" / "results.json"


def nested(depth: int) -> str:
    return "[" * depth + "]" * depth


def test_the_committed_results_read_within_the_limits():
    data = rf.read_results_json(COMMITTED)
    assert Results.from_dict(data).to_json() == COMMITTED.read_text(encoding="utf-8")


@pytest.mark.parametrize("depth", [rf.MAX_DEPTH + 1, 100_000])
def test_deep_nesting_is_refused_without_recursion_error(depth):
    assert rf.loads_bounded(nested(rf.MAX_DEPTH)) is not None  # at the limit: read
    # beyond the decoder's recursion limit the strict parser refuses it (resultscheck.parse)
    with pytest.raises(ResultsError, match=f"nested (deeper than {rf.MAX_DEPTH} levels|too deeply)"):
        Results.from_json(nested(depth))


def test_more_values_than_the_limit_are_refused():
    assert len(rf.loads_bounded("[" + ",".join(["0"] * (rf.MAX_NODES - 1)) + "]")) == rf.MAX_NODES - 1
    with pytest.raises(ResultsError, match=f"more than {rf.MAX_NODES} values"):
        rf.loads_bounded("[" + ",".join(["0"] * rf.MAX_NODES) + "]")


def test_a_file_over_the_size_limit_is_refused_unread(tmp_path, monkeypatch):
    monkeypatch.setattr(rf, "MAX_BYTES", 1000)
    big = tmp_path / "results.json"
    big.write_text("[" + " " * 999 + "]")
    with pytest.raises(FileRefused, match=r"file too large \(1001 bytes; a results.json is at most 1000 bytes\)"):
        rf.read_results_json(big)
    with pytest.raises(ResultsError, match="too large"):
        rf.loads_bounded(big.read_text())


def test_not_json_huge_integers_and_unreadable_files_are_results_errors(tmp_path):
    with pytest.raises(ResultsError, match="not JSON"):
        rf.loads_bounded("{")
    with pytest.raises(ResultsError, match="5000 digits is too large"):  # parsed as a marker, then refused
        Results.from_json('{"format": 1, "runs": ' + "9" * 5000 + "}")
    (tmp_path / "x.json").write_bytes(b"\xff\xfe")
    with pytest.raises(ResultsError, match="not UTF-8"):
        rf.read_results_json(tmp_path / "x.json")
    for path in (tmp_path / "missing.json", tmp_path):
        with pytest.raises(FileRefused, match=r"no such file|is a directory"):
            rf.read_results_json(path)


@pytest.mark.parametrize(
    "text, message",
    [
        (nested(rf.MAX_DEPTH + 1), f"nested deeper than {rf.MAX_DEPTH} levels"),
        (nested(100_000), "nested too deeply"),
        ("[" + ",".join(["1"] * (rf.MAX_NODES + 5)) + "]", "values: too large"),
    ],
)
def test_report_refuses_an_oversized_results_json_with_exit_2(tmp_path, text, message):
    src = tmp_path / "results.json"
    src.write_text(text)
    res = CliRunner().invoke(app, ["report", str(src), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and "Traceback" not in res.output
    assert f"error: {src}: " in res.output and message in res.output, res.output
    assert not (tmp_path / "o").exists()
