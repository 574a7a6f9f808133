"""``aebcheck replay MODEL [--case ID] --run N [--seed S] [--set P=V] [--btf FILE|-]``: one run, job by job.

Replays run ``N`` of the seed (the model's by default) exactly as the Monte
Carlo batch ran it, e.g. the counterexample a dossier names (``--case ID``: a run
of that test case, the model on the case's scenario), and prints every
step's instant after the chain's first step and every constrained
requirement's value in that run with whether it is violated. ``--btf`` writes
the run as a BTF trace (``aebcheck/report/btf.py``) for trace viewers.
Exit 0; 2 for a bad model, run or file.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.table import Table

from aebcheck.cli import EXIT_OK
from aebcheck.errors import UsageError
from aebcheck.model.types import MAX_RUN_INDEX, MAX_SEED

if TYPE_CHECKING:
    from aebcheck.model.types import Model


def replay(
    model_path: Path = typer.Argument(..., metavar="MODEL", help="Model file."),
    run: int = typer.Option(
        ..., "--run", "-r", min=0, max=MAX_RUN_INDEX, help="Run index (as in the dossier's counterexample)."
    ),
    seed: int | None = typer.Option(None, "--seed", "-s", min=0, max=MAX_SEED, help="Seed [default: the model's]."),
    sets: list[str] = typer.Option(
        [],
        "--set",
        metavar="PATH=VALUE",
        help="Override a model value (repeatable), as for the run being replayed (default: none).",
    ),
    case: str | None = typer.Option(
        None,
        "--case",
        metavar="ID",
        help="Replay a run of this test case (the model on the case's scenario, as in the dossier's "
        "test matrix; default: the model's own scenario).",
    ),
    btf: str | None = typer.Option(
        None,
        "--btf",
        metavar="FILE|-",
        help="Write the run as a BTF 2.1.3 trace ('-': stdout, then the tables go to stderr; default: none).",
    ),
) -> None:
    """Replay one run of MODEL job by job: its steps and its requirements' values."""
    from aebcheck.analysis import created_timestamp
    from aebcheck.analysis.evaluate import evaluate_model
    from aebcheck.cli.common import console, load, parse_sets, stderr_console, write_output
    from aebcheck.report.btf import btf_text, run_quantities
    from aebcheck.report.timeline import time_origin
    from aebcheck.sim import simulate
    from aebcheck.sim.timeline import replay as replay_run
    from aebcheck.sim.trace import NEVER

    err = stderr_console()
    created = created_timestamp()  # a malformed SOURCE_DATE_EPOCH fails before any simulation
    model = load(model_path, parse_sets(sets))
    if case is not None:
        model = _case(model, case)
    s = model.simulation.seed if seed is None else seed
    timeline = replay_run(model, run, s)
    batch = simulate(model, 1, s, start=run, jobs=1)  # the same run as the batch computes it
    out = err if btf == "-" else console()

    black = [st.id for c in model.chains if c.view == "black-box" for st in c.steps]
    name, first = time_origin(timeline.steps, black, ("the run start", 0))
    of = f" of test case {case}" if case is not None else ""
    out.print(f"{model.name}: run {run}{of} of seed {s}, ego speed {timeline.v0:g} m/s", markup=False, highlight=False)
    steps = Table()
    steps.add_column("step")
    steps.add_column(f"instant after {name}", justify="right")
    for sid, at in sorted(timeline.steps.items(), key=lambda kv: (kv[1] == NEVER, kv[1])):
        steps.add_row(sid, "did not occur" if at == NEVER else f"{(at - first) / 1e6:.6f} ms")
    out.print(steps)

    values = Table()
    for col in ("requirement", "value in this run", "violated"):
        values.add_column(col)
    for rid, ev in evaluate_model(model, batch).items():
        v = float(ev.values[0])
        shown = "step never occurred" if ev.missing[0] else f"{v:.6g} {ev.quantity.unit}"
        values.add_row(rid, shown, "[bold red]yes[/]" if ev.violated[0] else "no")
    out.print(values)
    jobs = ", ".join(f"{fid} {len(js)} ({sum(j.published for j in js)} published)" for fid, js in timeline.jobs.items())
    out.print(f"jobs: {jobs}", markup=False, highlight=False)
    if btf is not None:
        write_output(btf, btf_text(model, timeline, created=created, quantities=run_quantities(batch)))
    raise typer.Exit(EXIT_OK)


def _case(model: Model, case: str) -> Model:
    """``model`` on the scenario of its test case ``case`` (what ``run`` simulated for
    it); a usage error naming the cases for an unknown id."""
    from aebcheck.model.types import case_model

    cases = {c.id: c for c in model.test_cases}
    if case not in cases:
        known = ", ".join(cases) if cases else "none: the model has no test_cases"
        raise UsageError(f"--case {case!r}: no such test case in {model.name} (its test cases: {known})")
    return case_model(model, cases[case])


def register(app: typer.Typer) -> None:
    app.command("replay")(replay)
