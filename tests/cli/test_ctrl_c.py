"""Ctrl-C outside the Monte Carlo loop (which reports its partial results itself):
while the command line starts up, while the model loads, during the analytic
evaluation. Each exits 130 and says what it interrupted, writes nothing and
prints no traceback. The SIGINT is real, sent by the process to itself at the
step in question, so the test does not depend on timing."""

from __future__ import annotations

import os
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

#: in the child: ``aebcheck ARGV`` with a SIGINT sent to itself at one step.
#: ``import``: a meta-path hook interrupts the import of aebcheck.cli; otherwise
#: the function ``module:name`` sends it before it runs
CHILD = textwrap.dedent("""
    import importlib, os, signal, sys

    where, argv = sys.argv[1], sys.argv[2:]

    def ctrl_c():
        os.kill(os.getpid(), signal.SIGINT)

    if where == "import":
        class Hook:
            def find_spec(self, name, path=None, target=None):
                if name == "aebcheck.cli":
                    ctrl_c()
                return None
        sys.meta_path.insert(0, Hook())
    else:
        module, name = where.split(":")
        mod = importlib.import_module(module)
        real = getattr(mod, name)
        def interrupted(*args, **kwargs):
            ctrl_c()
            return real(*args, **kwargs)
        setattr(mod, name, interrupted)
    sys.argv = ["aebcheck", *argv]
    from aebcheck.__main__ import main
    main()
""")


def ctrl_c_at(where: str, *argv: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "SOURCE_DATE_EPOCH": "1759276800", "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-c", CHILD, where, *argv],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env,
        timeout=120,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


RUN = ["run", BASELINE, "--runs", "50", "-q", "--out", "d"]
FREQ = "functions.data_acquisition.activation.periodic.frequency"


@pytest.mark.parametrize(
    "where, argv, message",
    [
        ("import", RUN, "interrupted while starting up; no file written"),
        ("aebcheck.model:load_model", RUN, "interrupted while loading the model; no file written"),
        (
            "aebcheck.analysis.assemble:analytic_data",
            RUN,
            "interrupted during the analytic evaluation; no file written",
        ),
        ("aebcheck.analysis:judge", RUN, "interrupted while judging the runs; no file written"),
        (
            "aebcheck.analysis.analytic:evaluate_analytically",
            ["analyze", BASELINE, "--json", "a.json"],
            "interrupted during the analytic evaluation; no file written",
        ),
        (
            "aebcheck.model:load_model",
            ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--json", "o.json"],
            "interrupted while loading the model; no file written",
        ),
        (
            "aebcheck.model:load_model",
            ["sweep", BASELINE, "--vary", f"{FREQ}=10Hz,20Hz", "--out", "s"],
            "interrupted while loading the model and its configurations; no file written",
        ),
    ],
)
def test_ctrl_c_outside_the_simulation_says_what_it_interrupted(tmp_path, where, argv, message):
    proc = ctrl_c_at(where, *argv, cwd=tmp_path)
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr.strip().splitlines()[-1] == message, proc.stderr
    assert "Traceback" not in proc.stderr and list(tmp_path.iterdir()) == []


def test_any_other_ctrl_c_in_a_command_is_reported(monkeypatch, tmp_path):
    import aebcheck.cli.run as run_cli

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_cli, "print_results", interrupted)  # after the analysis, before any file
    res = CliRunner().invoke(app, ["run", BASELINE, "--runs", "50", "--out", str(tmp_path / "d")])
    assert res.exit_code == 130 and res.stderr.strip().splitlines()[-1] == "interrupted"
