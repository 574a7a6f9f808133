"""``aebcheck sweep`` and ``aebcheck optimize`` end to end over a model with two test cases,
one of which (HIGH) fails at short sensor ranges while the model's own ECREQs pass: the
table, sweep.json, the dossier and the exit codes count the cases."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from aebcheck.cli import app

ROOT = Path(__file__).resolve().parents[2]
CASES = str(ROOT / "tests" / "data" / "cases" / "two_cases.yaml")
R_MAX = "functions.data_acquisition.params.r_max"
ENV = {"SOURCE_DATE_EPOCH": "1759276800", "COLUMNS": "200"}
SCHEMA = json.loads((ROOT / "schemas" / "sweep.schema.json").read_text())


def invoke(*args: str):
    return CliRunner().invoke(app, list(args), env=ENV)


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "out"
    res = invoke(
        "sweep", CASES, "--vary", f"{R_MAX}=110m,200m", "--runs", "100", "--jobs", "1", "--out", str(out),
        "--fail-on-noncompliant",
    )  # fmt: skip
    return res, out


def test_fail_on_noncompliant_counts_a_failing_test_case(swept) -> None:
    res, _ = swept
    assert res.exit_code == 1, res.output
    assert "HIGH fail (ECREQ-NO-IMPACT" in res.stdout and "all 2 pass" in res.stdout
    assert "Test cases" in res.stdout
    assert "not passing: 1 of 2 configurations (1 with a test case that does not pass)" in res.stderr
    assert "=110m: fail (test cases not passing: HIGH)" in res.stderr and "=200m: pass\n" in res.stderr


def test_a_sweep_whose_cases_all_pass_exits_0(tmp_path: Path) -> None:
    res = invoke(
        "sweep", CASES, "--vary", f"{R_MAX}=200m", "--runs", "100", "--jobs", "1", "--out", str(tmp_path / "o"),
        "--fail-on-noncompliant",
    )  # fmt: skip
    assert res.exit_code == 0, res.output


def test_sweep_json_and_dossier_show_the_failing_cases(swept) -> None:
    _, out = swept
    doc = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
    jsonschema.validate(doc, SCHEMA)
    assert [c["failing_test_cases"] for c in doc["configurations"]] == [["HIGH"], []]
    md = (out / "sweep.md").read_text(encoding="utf-8")
    assert "## Test cases per configuration" in md and "| Test cases not passing |" in md
    assert "1 of 2 configurations pass every ECREQ and every test case." in md
    row = next(line for line in md.splitlines() if line.startswith("| 110m |") and "ECREQ-NO-IMPACT" in line)
    assert "**✘ fail** ECREQ-NO-IMPACT" in row
    assert (out / "figures" / "sweep-test-matrix.svg").is_file()
    # the figure of a requirement that judges the cases has a series per case beside the model's
    figure = (out / "figures" / "sweep-req-ecreq-no-impact.svg").read_text(encoding="utf-8")
    assert ">model<" in figure and ">test case LOW<" in figure and ">test case HIGH<" in figure
    assert "test case" not in (out / "figures" / "sweep-req-ecreq-1-1.svg").read_text(encoding="utf-8")
    html = (out / "sweep.html").read_text(encoding="utf-8")
    assert 'id="sec-matrix"' in html and html.count("<svg") == len(doc["requirements"]) + 1


def test_optimize_searches_until_every_case_passes(tmp_path: Path) -> None:
    res = invoke(
        "optimize", CASES, "--lever", R_MAX, "--range", "110m..200m", "--tolerance", "30m", "--runs", "120",
        "--max-runs", "240", "--seed", "3", "--jobs", "1", "--json", str(tmp_path / "opt.json"),
    )  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "smallest value of functions.data_acquisition.params.r_max for which every ECREQ and every " in res.stdout
    assert "170 m (it fails at 140 m)" in res.stdout
    assert "test cases not passing: HIGH" in res.stderr
    assert "test case HIGH: ECREQ-NO-IMPACT" in res.stdout  # the evidence table has the cases' rows
    # 4 points of 120 runs, each for the model and its two cases
    assert "runs simulated: 1440 (the model and its 2 test cases)" in res.stdout
    doc = json.loads((tmp_path / "opt.json").read_text(encoding="utf-8"))
    jsonschema.validate(doc, SCHEMA)
    assert doc["result"]["found"] == "170 m" and doc["test_cases"] == ["LOW", "HIGH"]
