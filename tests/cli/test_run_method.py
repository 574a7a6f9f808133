"""``aebcheck run --method auto|exact|mc`` and ``--executor dask``: which evidence decides,
shown on the terminal and in the outputs; Dask gives the bytes of a local run."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.analysis import Results
from aebcheck.cli import app

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
EPOCH = {"SOURCE_DATE_EPOCH": "1759276800", "COLUMNS": "200"}
#: the issue's done-when: a 1e-6 requirement on the 50 Hz variant
RARE = [
    "--set",
    "functions.data_acquisition.activation.periodic.frequency=50Hz",
    "--set",
    "requirements.ECREQ-2.acceptance.max_violation_rate=1e-6",
]


def run(*args: str):
    return CliRunner().invoke(app, ["run", *args], env=EPOCH)


def _ecreq2(path: Path) -> dict:
    data = json.loads(path.read_text(encoding="utf-8"))
    return next(e for e in data["requirements"] if e["id"] == "ECREQ-2")


def test_the_default_decides_a_1e6_requirement_by_its_exact_probability(tmp_path):
    """The issue's done-when command as written (the default ``--method auto``)."""
    res = run(BASELINE, *RARE, "--runs", "2000", "--jobs", "1", "--out", str(tmp_path / "d"))
    assert res.exit_code == 0, res.output
    assert "--method auto" in res.stdout and "Decided by" in res.stdout
    assert "ECREQ-2: pass by the exact probability 9.053e-07" in res.stdout
    assert "the Monte Carlo alone: inconclusive, 0 of 2000 runs" in res.stdout
    # the zero-tolerance ACQ-BUDGET: passed by the count, kept; its exact 1.8e-7 is named
    assert "note: ACQ-BUDGET: pass by the Monte Carlo (0 of 2000 runs, limit 0); its exact probability 1.781e-07" in (
        res.stdout
    )
    e = _ecreq2(tmp_path / "d" / "results.json")
    assert e["verdict"] == "pass" and e["decision"]["method"] == "exact" and e["violations"] == 0
    junit = (tmp_path / "d" / "junit.xml").read_text(encoding="utf-8")
    assert '<property name="method" value="auto" />' in junit and "decided by the exact probability" in junit
    md = (tmp_path / "d" / "dossier.md").read_text(encoding="utf-8")
    assert "**Decided by** | the exact probability 0.00009053 %" in md
    assert "max_violation_rate=1e-6 --out" in md  # the Reproduce command: the default needs no --method


def test_mc_leaves_it_to_the_monte_carlo_and_says_so(tmp_path):
    res = run(BASELINE, *RARE, "--runs", "2000", "--jobs", "1", "--method", "mc", "--out", str(tmp_path / "d"))
    assert res.exit_code == 1, res.output  # 0 of 2000 runs cannot show <= 1e-6
    e = _ecreq2(tmp_path / "d" / "results.json")
    assert e["verdict"] == "inconclusive" and "decision" not in e
    assert "--method mc" in res.stdout and "Decided by" in res.stdout and "exact probability" not in res.stdout
    assert json.loads((tmp_path / "d" / "results.json").read_text(encoding="utf-8"))["method"] == "mc"
    assert "--method mc --out" in (tmp_path / "d" / "dossier.md").read_text(encoding="utf-8")  # Reproduce repeats it


def test_the_default_on_a_model_the_monte_carlo_decides_keeps_the_outputs_as_they_were(tmp_path):
    """The 10 Hz case study: every exact value agrees with the Monte Carlo's verdict, so the
    default cites the Monte Carlo everywhere and the outputs do not mention methods."""
    res = run(BASELINE, "--runs", "10000", "--out", str(tmp_path / "d"))
    assert res.exit_code == 1, res.output  # ECREQ-2 fails, as in the paper
    data = json.loads((tmp_path / "d" / "results.json").read_text(encoding="utf-8"))
    assert "method" not in data and all("decision" not in e for e in data["requirements"] + data["budgets"])
    assert all(c["agrees"] for c in data["crosscheck"])
    assert "method" not in (tmp_path / "d" / "junit.xml").read_text(encoding="utf-8")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--method", "fast"], "--method must be one of auto, exact, mc"),
        (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler needs --executor dask"),
        (["--executor", "ray"], "--executor must be local or dask"),
    ],
)
def test_bad_choices_are_usage_errors(tmp_path, args, message):
    res = run(BASELINE, "--runs", "10", "--json", str(tmp_path / "r.json"), *args)
    assert res.exit_code == 2 and message in res.output
    assert not (tmp_path / "r.json").exists()


def test_dask_gives_the_bytes_of_a_local_run(tmp_path):
    sys.path.insert(0, str(ROOT / "tests"))
    from extras import extra

    extra("distributed")
    common = [BASELINE, "--runs", "600", "--method", "auto", "-q"]
    local = run(*common, "--jobs", "1", "--json", str(tmp_path / "local.json"))
    dask = run(*common, "--executor", "dask", "--jobs", "2", "--json", str(tmp_path / "dask.json"))
    assert local.exit_code == dask.exit_code == 1, dask.output
    assert (tmp_path / "local.json").read_bytes() == (tmp_path / "dask.json").read_bytes()


def test_optimize_method_exact_on_the_command_line():
    freq = "functions.data_acquisition.activation.periodic.frequency"
    args = ["optimize", BASELINE, "--lever", freq, "--range", "10Hz..20Hz", "--tolerance", "0.5Hz"]
    res = CliRunner().invoke(app, [*args, "--runs", "300", "--jobs", "1", "--method", "exact"], env=EPOCH)
    assert res.exit_code == 0, res.output
    assert f"{freq}=16.5 Hz: exact -> fail" in res.stderr and f"{freq}=17 Hz: 300 runs -> pass" in res.stderr
    assert "runs simulated: 300" in res.stdout and "17 Hz (it fails at 16.5 Hz)" in res.stdout
    bad = CliRunner().invoke(app, [*args, "--method", "auto"], env=EPOCH)
    assert bad.exit_code == 2 and "--method must be exact or mc" in bad.output


def test_rare_decides_by_importance_sampling_and_says_so(tmp_path, monkeypatch):
    import aebcheck.analysis.rare as rare

    monkeypatch.setattr(rare, "PILOT_RUNS", 300)  # the cross-entropy stages, cheaper than 1000 runs each
    # 500 biased runs give about +-8 %: a limit of 2e-6 leaves a margin that 1e-6 does not
    sets = [*RARE[:3], "requirements.ECREQ-2.acceptance.max_violation_rate=2e-6"]
    res = run(BASELINE, *sets, "--runs", "500", "--jobs", "2", "--method", "mc", "--rare", "--out", str(tmp_path / "d"))
    assert res.exit_code == 0, res.output
    assert "--method mc --rare" in res.stdout and "ECREQ-2: pass by importance sampling" in res.stdout
    e = _ecreq2(tmp_path / "d" / "results.json")
    d = e["decision"]
    assert d["method"] == "importance-sampling" and d["runs"] == 500 and d["ess"] >= 30
    assert d["interval"][0] <= 9.0533e-7 <= d["interval"][1] < 2e-6  # contains the exact value
    assert d["monte_carlo"] == "inconclusive" and d["bias"] and "stages of 300 pilot runs" in d["note"]
    md = (tmp_path / "d" / "dossier.md").read_text(encoding="utf-8")
    assert "**Decided by** | importance sampling:" in md and "effective sample size" in md
    assert "--rare --out" in md
    text = (tmp_path / "d" / "results.json").read_text(encoding="utf-8")
    again = Results.from_json(text)  # the schema and the checks accept it; nothing is lost
    assert again.rare and again.to_json() == text
