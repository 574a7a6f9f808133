"""A pipeline can gate on junit.xml: its failures are exactly the requirements that made
``aebcheck run`` exit non-zero (issue 16 item 1), for a compliant run, an inconclusive one
and with --allow-inconclusive; --junit-prefix and the overrides name the variant."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.cli import app

ROOT = Path(__file__).resolve().parents[2]
HZ20 = str(ROOT / "models" / "aeb_highway_20hz.yaml")
EPOCH = {"SOURCE_DATE_EPOCH": "1759276800"}


def _run(tmp_path, *args):
    out = tmp_path / "d"
    res = CliRunner().invoke(app, ["run", HZ20, "-q", "--out", str(out), *args], env=EPOCH)
    data = json.loads((out / "results.json").read_text(encoding="utf-8"))
    return res.exit_code, data, ET.parse(out / "junit.xml").getroot()


def _failed(root):
    return [c.get("name") for c in root.iter("testcase") if c.find("failure") is not None]


@pytest.mark.parametrize(
    ("runs", "extra", "code"),
    [
        ("2000", [], 0),  # compliant, although the ACQ budget fails: no JUnit failure
        ("300", ["--method", "mc"], 1),  # ECREQ-2 inconclusive: a failure of type Inconclusive
        ("300", ["--method", "mc", "--allow-inconclusive"], 0),  # allowed: skipped, no failure
        ("300", [], 0),  # the default: ECREQ-2 passes by its exact 0.38 %, no failure
    ],
)
def test_junit_failures_are_the_requirements_that_fail_the_exit_code(tmp_path, runs, extra, code):
    exit_code, data, root = _run(tmp_path, "--runs", runs, *extra)
    assert exit_code == code
    accepted = {"pass", "inconclusive"} if "--allow-inconclusive" in extra else {"pass"}
    failing = [r["id"] for r in data["requirements"] if r["verdict"] not in accepted]
    assert _failed(root) == failing and (code == 0) == (failing == [])
    assert root.get("failures") == str(len(failing)) and root.get("errors") == "0"
    assert [c.get("name") for c in root.iter("testcase")] == [r["id"] for r in data["requirements"]]
    if runs == "2000":
        assert any(b["verdict"] == "fail" for b in data["budgets"])  # the case the issue reported
    if code == 1:
        assert {f.get("type") for f in root.iter("failure")} == {"Inconclusive"}


def test_prefix_and_overrides_keep_variants_apart(tmp_path):
    _, _, root = _run(tmp_path, "--runs", "300", "--set", "simulation.seed=7", "--junit-prefix", "seed7")
    suite = root.find("testsuite")
    assert suite.get("name") == "seed7.aeb_highway_20hz"
    assert {c.get("classname") for c in suite.iter("testcase")} == {"seed7.aeb_highway_20hz"}
    props = {p.get("name"): p.get("value") for p in suite.iter("property")}
    assert props["set:simulation.seed"] == "7"


def test_a_bad_prefix_is_a_usage_error_before_simulating(tmp_path):
    res = CliRunner().invoke(app, ["run", HZ20, "--out", str(tmp_path / "d"), "--junit-prefix", "a\tb"], env=EPOCH)
    assert res.exit_code == 2 and "--junit-prefix" in res.stderr and not (tmp_path / "d").exists()


def test_report_renders_the_junit_with_the_same_options(tmp_path):
    _, _, _ = _run(tmp_path, "--runs", "300", "--method", "mc")
    out = tmp_path / "again"
    res = CliRunner().invoke(
        app,
        [
            *("report", str(tmp_path / "d" / "results.json"), "--out", str(out), "--format", "junit"),
            *("--junit-prefix", "p", "--allow-inconclusive"),
        ],
    )
    assert res.exit_code == 0, res.output
    root = ET.parse(out / "junit.xml").getroot()
    assert root.get("failures") == "0" and root.find("testsuite").get("name") == "p.aeb_highway_20hz"
    assert root.find("testsuite").get("skipped") == "1"
