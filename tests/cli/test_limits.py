"""Bounded work on the command line: --runs at most MAX_RUNS (exit 2 before any
simulation), --jobs at most JOBS_PER_CORE x the available cores (capped, with a warning)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

import aebcheck.levers.sweep as sweep_module
import aebcheck.sim as sim
from aebcheck import limits
from aebcheck.cli import app
from aebcheck.cli.common import capped_jobs, stderr_console

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
FREQ = "functions.data_acquisition.activation.periodic.frequency"
EPOCH = {"SOURCE_DATE_EPOCH": "1759276800"}
TOO_MANY = str(limits.MAX_RUNS + 1)


def invoke(*args: str):
    return CliRunner().invoke(app, list(args), env=EPOCH)


@pytest.fixture
def no_simulation(monkeypatch):
    """Any simulation fails the test at once (instead of running 10^8 runs)."""

    def refuse(*a, **k):
        raise AssertionError("simulated although the command line is refused")

    for module, name in ((sim, "simulate"), (sweep_module, "simulate"), (sweep_module, "submit_batch")):
        monkeypatch.setattr(module, name, refuse)


@pytest.mark.parametrize(
    "args",
    [
        ["run", BASELINE, "--runs", TOO_MANY],
        ["sweep", BASELINE, "--vary", f"{FREQ}=10Hz", "--runs", TOO_MANY],
        ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--runs", TOO_MANY],
        ["optimize", BASELINE, "--lever", FREQ, "--range", "10Hz..20Hz", "--runs", "10", "--max-runs", TOO_MANY],
    ],
    ids=["run", "sweep", "optimize", "optimize-max-runs"],
)
def test_runs_beyond_the_maximum_exit_2_before_simulating(args, no_simulation, tmp_path):
    res = invoke(*args, "--json", str(tmp_path / "out.json"))
    assert res.exit_code == 2, res.output
    assert str(limits.MAX_RUNS) in res.output and "Traceback" not in res.output
    assert not (tmp_path / "out.json").exists()


def test_the_model_runs_have_the_same_maximum(no_simulation, tmp_path):
    res = invoke("run", BASELINE, "--set", f"simulation.runs={TOO_MANY}", "--json", str(tmp_path / "r.json"))
    assert res.exit_code == 2 and f"simulation.runs must be at most {limits.MAX_RUNS}" in res.output


def test_available_cores_are_the_affinity_and_cap_the_jobs(monkeypatch):
    if hasattr(os, "sched_getaffinity"):
        assert limits.available_cores() == len(os.sched_getaffinity(0))
    monkeypatch.setattr(limits, "available_cores", lambda: 3)
    err = stderr_console()
    with err.capture() as seen:
        assert capped_jobs(None, err) is None and capped_jobs(6, err) == 6
    assert seen.get() == ""
    with err.capture() as seen:
        assert capped_jobs(64, err) == 6 == limits.JOBS_PER_CORE * 3
    assert "warning: --jobs 64 is more than 2 x the 3 available cores; using 6 workers" in seen.get()
    assert capped_jobs(64, err, remote=True) == 64  # a Dask scheduler's workers are not ours to count


def test_run_with_too_many_jobs_starts_the_capped_number_and_warns(monkeypatch, tmp_path):
    monkeypatch.setattr(limits, "available_cores", lambda: 1)
    seen, simulate = [], sim.simulate

    def recording(*args, jobs=None, **kwargs):
        seen.append(jobs)
        return simulate(*args, jobs=jobs, **kwargs)

    monkeypatch.setattr(sim, "simulate", recording)
    res = invoke("run", BASELINE, "--runs", "200", "--jobs", "64", "--json", str(tmp_path / "r.json"), "-q")
    assert res.exit_code in (0, 1), res.output
    assert seen == [2] and "--jobs 64 is more than 2 x the 1 available cores; using 2 workers" in res.stderr
