"""A counterexample per failing test case: the widest-margin violating run of the case (the
rule of the model's own counterexamples) in results.json, the terminal and the dossier, and
``aebcheck replay --case ID`` reproducing it step for step."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from typer.testing import CliRunner

from aebcheck.analysis.evaluate import evaluate_model
from aebcheck.analysis.results import Results
from aebcheck.cli import app
from aebcheck.model import load_model
from aebcheck.model.types import case_model
from aebcheck.sim import simulate

ROOT = Path(__file__).resolve().parents[2]
CASES = str(ROOT / "tests" / "data" / "cases" / "two_cases.yaml")
SHORT = "functions.data_acquisition.params.r_max=140m"  # HIGH fails there, LOW passes
ENV = {"SOURCE_DATE_EPOCH": "1759276800", "COLUMNS": "60"}
SCHEMA = json.loads((ROOT / "schemas" / "results.schema.json").read_text(encoding="utf-8"))


def invoke(*args: str):
    return CliRunner().invoke(app, list(args), env=ENV)


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    out = tmp_path_factory.mktemp("cx") / "out"
    res = invoke("run", CASES, "--set", SHORT, "--runs", "200", "--jobs", "1", "--out", str(out))
    return res, out, json.loads((out / "results.json").read_text(encoding="utf-8"))


def test_a_failing_case_has_a_counterexample_per_requirement_that_does_not_pass(ran) -> None:
    res, _, data = ran
    assert res.exit_code == 1, res.output
    jsonschema.validate(data, SCHEMA)
    low, high = data["test_cases"]
    assert low["verdict"] == "pass" and "counterexamples" not in low  # a passing case keeps its entry
    assert sorted(low) == ["id", "paragraphs", "requirements", "scenario", "title", "verdict"]
    not_passing = [v["requirement"] for v in high["requirements"] if v["verdict"] != "pass"]
    assert [cx["requirement"] for cx in high["counterexamples"]] == not_passing == ["ECREQ-NO-IMPACT", "ECREQ-2"]
    assert Results.from_dict(data).to_dict() == data
    assert "Counterexample: ECREQ-NO-IMPACT is violated worst in run" in res.stdout
    assert "--case HIGH" in res.stdout


def test_the_counterexample_is_the_widest_margin_violation_of_the_case(ran) -> None:
    _, _, data = ran
    model = load_model(CASES, overrides=dict([SHORT.split("=")]))
    high = next(c for c in model.test_cases if c.id == "HIGH")
    variant = case_model(model, high)
    batch = simulate(variant, 200, data["seed"], jobs=1)
    ev = evaluate_model(variant, batch)["ECREQ-NO-IMPACT"]  # impact speed <= 0 km/h: the fastest impact
    worst = int(np.argmax(np.where(ev.violated, ev.values, -np.inf)))
    cx = data["test_cases"][1]["counterexamples"][0]
    assert cx["run"] == int(batch.run_index[worst]) and cx["value"] == pytest.approx(float(ev.values[worst]))
    assert cx["steps"] == dict(zip(batch.step_ids, batch.times[worst].tolist(), strict=True))
    # a run of the case's scenario, not of the model's own (20 m/s): the model's batch differs there
    own = simulate(model, 200, data["seed"], jobs=1)
    assert own.times[worst].tolist() != batch.times[worst].tolist()


def test_the_dossier_shows_it_and_its_replay_command_reproduces_it(ran, tmp_path: Path) -> None:
    _, out, data = ran
    md = (out / "dossier.md").read_text(encoding="utf-8")
    cx = data["test_cases"][1]["counterexamples"][0]
    assert f"#### Counterexample of test case HIGH: run {cx['run']}, the worst violation of ECREQ-NO-IMPACT" in md
    assert (out / "figures" / "case-high-req-ecreq-no-impact-counterexample.svg").is_file()
    html = (out / "dossier.html").read_text(encoding="utf-8")
    assert "Counterexample of test case HIGH" in html
    command = next(line for line in md.splitlines() if line.startswith("aebcheck replay") and "--case HIGH" in line)
    args = shlex.split(command)[1:]
    assert args[args.index("--run") + 1] == str(cx["run"])
    btf = tmp_path / "run.btf"
    args[args.index("--btf") + 1] = str(btf)
    res = CliRunner().invoke(app, args, env={**ENV, "COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    assert f"run {cx['run']} of test case HIGH" in res.stdout and btf.is_file()
    shown = dict(re.findall(r"│ (\w+) +│ +(-?[\d.]+) ms │", res.stdout))
    t0 = cx["steps"]["t0"]
    assert shown and {sid: round(float(v) * 1e6) for sid, v in shown.items()} == {
        sid: at - t0 for sid, at in cx["steps"].items() if at >= 0
    }


def test_replay_of_an_unknown_case_is_a_usage_error(tmp_path: Path) -> None:
    res = invoke("replay", CASES, "--case", "MIDDLE", "--run", "0")
    assert res.exit_code == 2 and "MIDDLE" in res.stderr and "LOW, HIGH" in res.stderr
    assert "Traceback" not in res.stderr
    baseline = str(ROOT / "models" / "aeb_highway_baseline.yaml")
    res = invoke("replay", baseline, "--case", "S-40", "--run", "0")
    assert res.exit_code == 2 and "has no test_cases" in res.stderr


def test_report_renders_the_case_counterexamples_from_results_json_alone(ran, tmp_path: Path) -> None:
    _, out, _ = ran
    again = tmp_path / "again"
    res = invoke("report", str(out / "results.json"), "--out", str(again))
    assert res.exit_code == 0, res.output
    name = "figures/case-high-req-ecreq-no-impact-counterexample.svg"
    assert (again / name).read_bytes() == (out / name).read_bytes()
    md = (again / "dossier.md").read_text(encoding="utf-8").replace(str(again), "OUT")
    assert md == (out / "dossier.md").read_text(encoding="utf-8").replace(str(out), "OUT")
