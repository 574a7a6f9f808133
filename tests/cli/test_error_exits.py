"""The command line maps errors in one place (``aebcheck.cli.exit_for``): an
AebcheckError prints its lines and exits with its code, whichever command raised
it; a defect prints one ``internal error: ...; details in FILE`` line, writes the
traceback into FILE (never into an output directory) and exits 70; never a bare
traceback, through CliRunner as through the console script's ``main``."""

from __future__ import annotations

import errno
import os
import re
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.cli import app

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
FREQ = "functions.data_acquisition.activation.periodic.frequency"
INTERNAL = re.compile(r"internal error: (\w+): (.*); details in (/.+\.txt)")


@pytest.fixture
def cli(tmp_path, monkeypatch):
    """``cli(*args, env=...)`` in ``tmp_path`` with the crash reports in ``tmp_path/cache``."""
    monkeypatch.chdir(tmp_path)

    def invoke(*args: str, env: dict | None = None):
        return CliRunner().invoke(
            app,
            list(args),
            env={"SOURCE_DATE_EPOCH": "1759276800", "XDG_CACHE_HOME": str(tmp_path / "cache"), **(env or {})},
        )

    return invoke


def _one_line(res) -> str:
    assert "Traceback" not in res.output, res.output
    lines = res.stderr.splitlines()
    assert len(lines) == 1, res.stderr
    return lines[0]


# --- every former ad-hoc error: its message, exit 2 ----------------------------------------

BAD = "bad.json"  # '{' in the test's directory
MISSING_DIR = "/nonexistent-aebcheck-dir"


@pytest.mark.parametrize(
    "args, env, line",
    [
        # CreatedError
        (
            ["run", BASELINE],
            {"SOURCE_DATE_EPOCH": "x"},
            "error: SOURCE_DATE_EPOCH must be an integer number of seconds "
            "from 0 to 253402300799 (9999-12-31T23:59:59Z), got 'x'",
        ),
        # ModelError: one line per problem
        (["run", "missing.yaml"], {}, "missing.yaml: error: no such file"),
        (["analyze", "missing.yaml"], {}, "missing.yaml: error: no such file"),
        (["sweep", "missing.yaml", "--vary", f"{FREQ}=10Hz,20Hz"], {}, "missing.yaml: error: no such file"),
        # LeverError
        (
            ["sweep", BASELINE, "--vary", "a.b"],
            {},
            "error: cannot read --vary 'a.b': write PATH=V1,V2,... or PATH=LO..HI:STEP",
        ),
        (["optimize", BASELINE, "--lever", FREQ, "--range", "20Hz"], {}, None),
        # OutDirError, with the option it came from
        (
            ["run", BASELINE, "--out", "."],
            {},
            "error: --out: the output directory '.' names no directory of its own (it "
            "must not be empty, '.', '..' or '/', since the dossier replaces it whole); give one such as reports/NAME",
        ),
        # ReportError
        (
            ["run", BASELINE, "--format", "pdf", "--out", "d"],
            {},
            "error: unknown format(s) pdf; choose from html,md,json,junit",
        ),
        (
            ["report", BAD, "--out", "d", "--format", "pdf"],
            {},
            "error: unknown format(s) pdf; choose from html,md,json,junit",
        ),
        # UsageError
        (["run", BASELINE, "--format", "html"], {}, "error: --format needs --out DIR"),
        (
            ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--goal", "mid"],
            {},
            "error: --goal must be min or max, got 'mid'",
        ),
        (
            ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--runs", "10", "--max-runs", "5"],
            {},
            "error: --max-runs (5) must be at least --runs (10)",
        ),
        # ExecutorError
        (
            ["sweep", BASELINE, "--vary", f"{FREQ}=10Hz,20Hz", "--executor", "nope"],
            {},
            "error: unknown executor 'nope': use local or dask",
        ),
        (
            ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--scheduler", "tcp://x:1"],
            {},
            "error: --scheduler needs --executor dask",
        ),
        # ResultsError, with the file it is in; FileError
        (
            ["report", BAD, "--out", "d"],
            {},
            "error: bad.json: not JSON: Expecting property name enclosed in double quotes: line 2 column 1 (char 2)",
        ),
        (
            ["report", "missing.json", "--out", "d"],
            {},
            "error: cannot read missing.json: [Errno 2] No such file or directory: 'missing.json'",
        ),
        (
            ["analyze", BASELINE, "--json", f"{MISSING_DIR}/a.json"],
            {},
            f"error: cannot write {MISSING_DIR}/a.json: No such file or directory",
        ),
        # UnknownBehavior
        (
            ["behaviors", "sensor.truncated_exponentail"],
            {},
            "error: unknown behavior 'sensor.truncated_exponentail'; did you mean 'sensor.truncated_exponential'?",
        ),
    ],
)
def test_each_error_gives_its_message_and_exit_2(cli, tmp_path, args, env, line):
    (tmp_path / BAD).write_text("{\n", encoding="utf-8")
    res = cli(*args, env=env)
    assert res.exit_code == 2, res.output
    shown = _one_line(res)
    if line is None:
        assert shown.startswith("error: ")
    else:
        assert shown == line
    assert sorted(p.name for p in tmp_path.iterdir()) == [BAD]  # nothing written, no crash report


def test_a_btf_error_and_a_plugin_error_exit_2(cli, monkeypatch):
    import aebcheck.cli.validate as validate
    import aebcheck.report.btf as btf
    from aebcheck.model.registry import PluginError

    def clash(*args, **kwargs):
        raise btf.BTFError("function ids 'a b' and 'a_b' both become the BTF name 'a_b'; rename one")

    monkeypatch.setattr(btf, "btf_text", clash)
    res = cli("replay", BASELINE, "--run", "0", "--btf", "-")
    assert (
        res.exit_code == 2
        and res.stderr.splitlines()[-1]
        == "error: function ids 'a b' and 'a_b' both become the BTF name 'a_b'; rename one"
    )

    def clashing_plugins():
        raise PluginError("behavior 'x' of plugin p is already registered")

    monkeypatch.setattr(validate, "schema_text", clashing_plugins)
    res = cli("schema")
    assert res.exit_code == 2 and _one_line(res) == "error: behavior 'x' of plugin p is already registered"


def _simulation_error(monkeypatch):
    import aebcheck.sim as sim

    def cannot(*args, **kwargs):
        raise sim.SimulationError("run 0: ego speed 1 m/s is too low")

    monkeypatch.setattr(sim, "simulate", cannot)


def test_a_simulation_error_in_a_run_exits_2(cli, monkeypatch, tmp_path):
    _simulation_error(monkeypatch)
    res = cli("run", BASELINE, "--runs", "5", "--out", "d")
    assert res.exit_code == 2 and _one_line(res) == "error: run 0: ego speed 1 m/s is too low"
    assert not (tmp_path / "d").exists()


def test_an_interruption_that_reaches_the_command_line_exits_130(cli, monkeypatch):
    # replay has no partial results to show: before, simulate's Interrupted was a traceback
    import aebcheck.sim as sim
    from aebcheck.sim.montecarlo import empty_batch

    def interrupted(model, *args, **kwargs):
        raise sim.Interrupted(empty_batch(model), 0)

    monkeypatch.setattr(sim, "simulate", interrupted)
    res = cli("replay", BASELINE, "--run", "0")
    assert res.exit_code == 130 and _one_line(res) == "interrupted after 0 completed runs"


# --- a defect: one line, a report, exit 70 -------------------------------------------------


def _boom(*args, **kwargs):
    raise RuntimeError("boom: a defect")


def _report(line: str, tmp_path: Path, kind: str = "RuntimeError", message: str = "boom: a defect") -> str:
    match = INTERNAL.fullmatch(line)
    assert match and match.group(1) == kind and match.group(2) == message, line
    path = Path(match.group(3))
    assert path.parent == tmp_path / "cache" / "aebcheck", path
    text = path.read_text(encoding="utf-8")
    assert "Traceback (most recent call last)" in text and text.rstrip().endswith(f"{kind}: {message}")
    return text


def test_an_unexpected_exception_in_run_is_one_line_a_report_and_exit_70(cli, monkeypatch, tmp_path):
    import aebcheck.cli.run as run_cli

    monkeypatch.setattr(run_cli, "execute", _boom)
    res = cli("run", BASELINE, "--runs", "5", "--out", "d")
    assert res.exit_code == 70 and res.stdout == ""
    text = _report(_one_line(res), tmp_path)
    assert "in _boom" in text and "cli/run.py" in text
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]  # no dossier, nothing half-written


@pytest.mark.parametrize("defect", [True, False])
def test_the_console_script_maps_the_same_way(defect, monkeypatch, tmp_path, capsys):
    import aebcheck.cli.run as run_cli
    from aebcheck.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    if defect:
        monkeypatch.setattr(run_cli, "execute", _boom)
    else:
        _simulation_error(monkeypatch)
    monkeypatch.setattr(sys, "argv", ["aebcheck", "run", BASELINE, "--runs", "5", "-q", "--json", "-"])
    with pytest.raises(SystemExit) as exc:
        main()
    captured = capsys.readouterr()
    (line,) = captured.err.splitlines()
    assert "Traceback" not in captured.err and captured.out == ""
    if defect:
        assert exc.value.code == 70
        _report(line, tmp_path)
    else:
        assert exc.value.code == 2 and line == "error: run 0: ego speed 1 m/s is too low"


def test_a_defect_in_validate_is_an_internal_error_not_a_problem(cli, monkeypatch, tmp_path):
    import aebcheck.cli.validate as validate

    monkeypatch.setattr(validate, "check_model", _boom)
    res = cli("validate", BASELINE)
    assert res.exit_code == 70
    _report(_one_line(res), tmp_path)


def test_a_defect_in_the_group_callback_and_outside_any_command(cli, monkeypatch, tmp_path, capsys):
    import aebcheck.cli as cli_module

    monkeypatch.setattr(cli_module, "_plugin_warnings", _boom)
    res = cli("behaviors")
    assert res.exit_code == 70
    _report(_one_line(res), tmp_path)

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setattr(cli_module, "app", _boom)  # typer itself failing, before any command
    with pytest.raises(SystemExit) as exc:
        cli_module.main()
    assert exc.value.code == 70
    _report(capsys.readouterr().err.strip(), tmp_path)


def test_a_report_that_cannot_be_written_is_said_on_the_line(cli, monkeypatch, tmp_path):
    import tempfile

    import aebcheck.cli.run as run_cli

    blocker = tmp_path / "blocker"
    blocker.write_text("", encoding="utf-8")
    monkeypatch.setattr(tempfile, "tempdir", str(blocker / "tmp"))
    monkeypatch.setattr(run_cli, "execute", _boom)
    res = cli("run", BASELINE, "--runs", "5", "--out", "d", env={"XDG_CACHE_HOME": str(blocker)})
    assert res.exit_code == 70
    line = _one_line(res)
    assert line.startswith("internal error: RuntimeError: boom: a defect; the traceback could not be written (")


def test_a_closed_stdout_is_still_typer_s_quiet_exit_1(cli, monkeypatch, tmp_path):
    import aebcheck.cli.behaviors as behaviors

    def closed(*args, **kwargs):
        raise BrokenPipeError(errno.EPIPE, "Broken pipe")

    monkeypatch.setattr(behaviors, "describe", closed)
    res = cli("behaviors")
    assert res.exit_code == 1 and "internal error" not in res.output
    assert not (tmp_path / "cache").exists()


def test_a_defect_while_the_command_line_is_imported(tmp_path):
    child = textwrap.dedent("""
        import sys
        class Broken:
            def find_spec(self, name, path=None, target=None):
                if name == "aebcheck.cli":
                    raise ImportError("a broken installation")
        sys.meta_path.insert(0, Broken())
        sys.argv = ["aebcheck", "behaviors"]
        from aebcheck.__main__ import main
        main()
    """)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "XDG_CACHE_HOME": str(tmp_path / "cache")}
    proc = subprocess.run(
        [sys.executable, "-c", child],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    assert proc.returncode == 70 and proc.stdout == ""
    (line,) = proc.stderr.splitlines()
    _report(line, tmp_path, "ImportError", "a broken installation")
