"""``aebcheck run`` end to end: exit codes, verdicts on the shipped models,
byte-identical JSON across --jobs, atomic output, interruption."""

from __future__ import annotations

import json
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.cli import app

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
BASELINE = str(MODELS / "aeb_highway_baseline.yaml")
HZ20 = str(MODELS / "aeb_highway_20hz.yaml")
EPOCH = {"SOURCE_DATE_EPOCH": "1759276800"}


def run(*args: str, env: dict | None = None):
    return CliRunner().invoke(app, ["run", *args], env={**EPOCH, **(env or {})})


def _by_id(items):
    return {x["id"]: x for x in items}


@pytest.fixture(scope="module")
def baseline_json(tmp_path_factory) -> tuple[int, dict, str]:
    out = tmp_path_factory.mktemp("baseline") / "results.json"
    res = run(BASELINE, "--runs", "3000", "--jobs", "2", "--json", str(out))
    return res.exit_code, json.loads(out.read_text(encoding="utf-8")), res.stdout


def test_baseline_fails_on_the_warning_lead_time(baseline_json):
    code, data, stdout = baseline_json
    assert code == 1
    reqs = _by_id(data["requirements"])
    assert reqs["ECREQ-2"]["verdict"] == "fail" and reqs["ECREQ-2"]["interval"][0] > 0.01
    assert reqs["ECREQ-1.1"]["verdict"] == "pass" and reqs["ECREQ-1.2"]["verdict"] == "pass"
    top = next(rc for rc in data["root_causes"] if rc["requirement"] == "ECREQ-2")
    assert top["budget"] == "ACQ-BUDGET" and top["lift"] > 1.0
    assert _by_id(data["paragraphs"])["UN-R131 5.2.1.1"]["verdict"] == "does-not-comply"
    assert data["runs"] == 3000 and data["seed"] == 20251001 and data["created"] == "2025-10-01T00:00:00Z"
    # the terminal view: both tables and the root-cause line
    assert "ECREQ-2" in stdout and "DET-ERROR-RATE" in stdout and "NOT COMPLIANT" in stdout
    assert "ECREQ-2 (fail): ACQ-BUDGET violated in" in stdout
    # and the counterexample, with the command that replays it
    (cx,) = data["counterexamples"]
    assert cx["requirement"] == "ECREQ-2" and cx["value"] < 800
    assert (
        f"Counterexample: ECREQ-2 is violated worst in run {cx['run']} "
        f"({cx['value']:.6g} ms); aebcheck replay {shlex.quote(BASELINE)} --run {cx['run']} --seed 20251001"
    ) in stdout


def test_same_seed_gives_byte_identical_json_for_any_jobs(tmp_path, baseline_json):
    one = tmp_path / "one.json"
    assert run(BASELINE, "--runs", "3000", "--jobs", "1", "--json", str(one), "--quiet").exit_code == 1
    _, data, _ = baseline_json
    two = json.dumps(data, indent=2, ensure_ascii=False) + "\n"
    assert one.read_text(encoding="utf-8") == two


def test_20hz_passes(tmp_path):
    out = tmp_path / "r.json"
    res = run(HZ20, "--runs", "3000", "--json", str(out))
    data = json.loads(out.read_text(encoding="utf-8"))
    assert res.exit_code == 0, res.output
    assert _by_id(data["requirements"])["ECREQ-2"]["verdict"] == "pass"
    assert "COMPLIANT" in res.stdout


def test_set_override_reaches_the_model(tmp_path):
    out = tmp_path / "r.json"
    res = run(
        BASELINE,
        "--runs",
        "3000",
        "--json",
        str(out),
        "-q",
        "--set",
        "functions.data_acquisition.activation.periodic.frequency=20 Hz",
    )
    assert res.exit_code == 0
    doc = json.loads(out.read_text(encoding="utf-8"))["model"]["document"]
    assert doc["functions"]["data_acquisition"]["activation"]["periodic"]["frequency"] == "20 Hz"


def test_inconclusive_exits_1_unless_allowed(tmp_path):
    out = tmp_path / "r.json"
    res = run(HZ20, "--runs", "40", "--method", "mc", "--json", str(out), "-q")  # the default: exact decides
    data = json.loads(out.read_text(encoding="utf-8"))
    assert _by_id(data["requirements"])["ECREQ-2"]["verdict"] == "inconclusive"
    assert _by_id(data["requirements"])["ECREQ-2"]["runs_to_decide"] > 40
    assert res.exit_code == 1
    assert run(HZ20, "--runs", "40", "--method", "mc", "--json", str(out), "-q", "--allow-inconclusive").exit_code == 0


def test_bad_model_exits_2_with_positions(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("aebcheck: 1\nname: x\nfunctions: 3\n", encoding="utf-8")
    res = run(str(bad), "--json", str(tmp_path / "r.json"))
    assert res.exit_code == 2
    assert f"{bad}:" in res.stderr and "error:" in res.stderr and "Traceback" not in res.output
    assert not (tmp_path / "r.json").exists()


@pytest.mark.parametrize("args", [["--runs", "0"], ["--set", "novalue"], ["--jobs", "0"]])
def test_usage_errors_exit_2(args, tmp_path):
    res = run(BASELINE, *args, "--json", str(tmp_path / "r.json"))
    assert res.exit_code == 2 and "Traceback" not in res.output


def test_bad_source_date_epoch_exits_2(tmp_path):
    res = run(BASELINE, "--json", str(tmp_path / "r.json"), env={"SOURCE_DATE_EPOCH": "soon"})
    assert res.exit_code == 2 and "SOURCE_DATE_EPOCH" in res.stderr


def test_unwritable_output_exits_2_and_leaves_nothing(tmp_path):
    res = run(BASELINE, "--runs", "20", "-q", "--json", str(tmp_path / "missing-dir" / "r.json"))
    assert res.exit_code == 2 and "cannot write" in res.stderr


def test_atomic_write_leaves_no_temporary_file(tmp_path):
    out = tmp_path / "r.json"
    out.write_text("old", encoding="utf-8")
    run(BASELINE, "--runs", "20", "-q", "--json", str(out))
    assert json.loads(out.read_text(encoding="utf-8"))["runs"] == 20
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_json_to_stdout_is_pure_json(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "aebcheck", "run", BASELINE, "--runs", "30", "--json", "-"],
        capture_output=True,
        text=True,
        env={**EPOCH, "PATH": ""},
        cwd=tmp_path,
        timeout=60,
    )
    assert proc.returncode == 1
    data = json.loads(proc.stdout)
    assert data["runs"] == 30 and "Requirements" in proc.stderr  # the table went to stderr
    assert list(tmp_path.iterdir()) == []  # and no results.json


@pytest.fixture
def interrupt_after(monkeypatch):
    """``interrupt_after(n)``: from then on, a simulation is interrupted once ``n`` runs completed."""
    import aebcheck.sim as sim

    real = sim.simulate

    def arm(n: int) -> None:
        def interrupted(model, runs, seed, **kw):
            partial = real(model, n, seed, jobs=1)
            raise sim.Interrupted(partial, partial.runs)

        monkeypatch.setattr(sim, "simulate", interrupted)

    return arm


def test_interrupt_prints_partial_statistics_and_writes_nothing(tmp_path, interrupt_after):
    interrupt_after(50)
    out = tmp_path / "r.json"
    res = run(BASELINE, "--runs", "1000", "--json", str(out))
    assert res.exit_code == 130
    assert "PARTIAL" in res.output and "50 of 1000" in res.output and "ECREQ-2" in res.output
    assert not out.exists() and list(tmp_path.iterdir()) == []


# --- --out: the dossier straight after the run -------------------------------------------


def test_out_writes_the_dossier_with_analytic_and_reproduce(tmp_path, monkeypatch):
    import jsonschema

    from aebcheck.analysis import Results

    monkeypatch.chdir(tmp_path)
    res = run(
        BASELINE,
        "--runs",
        "600",
        "-q",
        "--out",
        "d",
        "--set",
        "simulation.runs=600",
        "--set",
        "scenario.description=a b",
    )
    assert res.exit_code == 1, res.output
    assert sorted(p.name for p in (tmp_path / "d").iterdir()) == [
        "dossier.html",
        "dossier.md",
        "figures",
        "junit.xml",
        "results.json",
    ]
    assert not (tmp_path / "results.json").exists()  # --out alone writes no ./results.json
    text = (tmp_path / "d" / "results.json").read_text(encoding="utf-8")
    data = json.loads(text)
    schema = json.loads((ROOT / "schemas" / "results.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator(schema).validate(data)
    assert Results.from_json(text).to_json() == text
    assert data["model"]["overrides"] == {"simulation.runs": "600", "scenario.description": "a b"}
    assert data["analytic"]["format"] == 1 and len(data["crosscheck"]) == 4
    assert all(c["agrees"] and c["confidence"] == 0.999 for c in data["crosscheck"])
    md = (tmp_path / "d" / "dossier.md").read_text(encoding="utf-8")
    assert (
        f"SOURCE_DATE_EPOCH=1759276800 aebcheck run {shlex.quote(BASELINE)} --runs 600 --seed 20251001 "
        "--set simulation.runs=600 --set 'scenario.description=a b' --out d\n"
    ) in md
    assert "never a number" in md and "## Analytic vs simulated" in md


def test_format_subset_and_json_beside_out(tmp_path):
    out = tmp_path / "d"
    res = run(
        BASELINE, "--runs", "50", "-q", "--out", str(out), "--format", "junit,md", "--json", str(tmp_path / "r.json")
    )
    assert res.exit_code == 1, res.output
    assert sorted(p.name for p in out.iterdir()) == ["dossier.md", "figures", "junit.xml"]
    assert "--format md,junit" in (out / "dossier.md").read_text(encoding="utf-8")
    assert json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["runs"] == 50


@pytest.mark.parametrize("args", [["--format", "html"], ["--out", "OUT", "--format", "pdf"], ["--out", "FILE"]])
def test_out_usage_errors_exit_2_before_simulating(args, tmp_path):
    (tmp_path / "FILE").write_text("x", encoding="utf-8")
    args = [str(tmp_path / a) if a in ("OUT", "FILE") else a for a in args]
    res = run(BASELINE, "--runs", "20", *args)
    assert res.exit_code == 2 and "error:" in res.stderr and "Traceback" not in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["FILE"]


def test_interrupted_run_with_out_writes_nothing(tmp_path, interrupt_after):
    interrupt_after(30)
    res = run(BASELINE, "--runs", "1000", "--out", str(tmp_path / "d"), "--json", str(tmp_path / "r.json"))
    assert res.exit_code == 130 and "PARTIAL" in res.output
    assert list(tmp_path.iterdir()) == []


def test_errors_are_one_line_each_whatever_the_terminal_width(tmp_path):
    """Editors and CI parse ``path: error: ...``; rich must not wrap it at the width."""
    bad = "functions.data_acquisition.activation.periodic.frequncy=20Hz"
    proc = subprocess.run(
        [sys.executable, "-m", "aebcheck", "run", BASELINE, "-q", "--set", bad],
        capture_output=True,
        text=True,
        env={**EPOCH, "PATH": "", "COLUMNS": "60"},
        cwd=tmp_path,
        timeout=60,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "did you mean 'frequency'?" in lines[0]
    assert not (tmp_path / "reports").exists()


@pytest.mark.parametrize("command", [["run", "--runs", "3", "--jobs", "1", "-q"], ["replay", "--run", "0"]])
def test_a_run_that_floods_the_event_queue_exits_2_with_one_line(command, tmp_path, monkeypatch, capsys):
    # issue 15 item 9: the engine's bound on events per run (10^7; here 50) ends the run
    # with a SimulationError, which the command line reports as an error (no traceback)
    import aebcheck.sim.engine as engine
    from aebcheck.cli import main

    monkeypatch.setattr(engine, "MAX_EVENTS_PER_RUN", 50)
    monkeypatch.setenv("SOURCE_DATE_EPOCH", EPOCH["SOURCE_DATE_EPOCH"])
    out = tmp_path / "out"
    extra = ["--out", str(out)] if command[0] == "run" else []
    monkeypatch.setattr(sys, "argv", ["aebcheck", command[0], BASELINE, *command[1:], *extra])
    with pytest.raises(SystemExit) as exc:
        main()
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: run 0: function '") and "floods the event queue" in err, err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()  # nothing written


def test_a_period_too_small_for_the_horizon_is_refused_at_its_line(tmp_path):
    text = (
        Path(BASELINE)
        .read_text(encoding="utf-8")
        .replace("activation: {periodic: {frequency: 10 Hz, phase: random}}", "activation: {periodic: {period: 1 ns}}")
    )
    path = tmp_path / "one_ns.yaml"
    path.write_text(text, encoding="utf-8")
    res = CliRunner().invoke(app, ["validate", str(path)])  # run loads it through the same checks
    line = text[: text.index("period: 1 ns")].count("\n") + 1
    assert res.exit_code == 1
    assert f"{path}:{line}:" in res.stderr and "function 'data_acquisition' is activated every 1 ns" in res.stderr


def test_a_variant_switching_frequency_to_period_with_null_validates_and_runs(tmp_path):
    variant = tmp_path / "period.yaml"
    variant.write_text(
        f"aebcheck: 1\nextends: {BASELINE}\nname: period_variant\nfunctions:\n  data_acquisition:\n"
        "    activation: {periodic: {period: 50 ms, frequency: null}}\n",
        encoding="utf-8",
    )
    validated = CliRunner().invoke(app, ["validate", str(variant)])
    assert validated.exit_code == 0, validated.output
    out = tmp_path / "r.json"
    res = run(str(variant), "--runs", "400", "-q", "--json", str(out))
    assert res.exit_code in (0, 1), res.output
    periodic = json.loads(out.read_text(encoding="utf-8"))["model"]["document"]["functions"]["data_acquisition"]
    assert periodic["activation"]["periodic"] == {"period": "50 ms", "phase": "random"}
