"""``aebcheck sweep MODEL --vary PATH=V1,V2,...``: a grid of lever values, each judged.

Prints a verdict table (a row per configuration, a column per ECREQ), writes
``sweep.json`` (``schemas/sweep.schema.json``) and the sweep dossier
(``sweep.html``, ``sweep.md``, ``figures/``) into ``--out``. Exit code: 0 when
the sweep completed (its verdicts are data, not a judgement of one design;
``--fail-on-noncompliant`` makes a configuration that does not pass, an ECREQ or a test
case, exit 1, to gate CI),
2 for bad input, 130 when interrupted (completed configurations are printed,
marked PARTIAL; no file is written).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from aebcheck.cli import EXIT_FAIL, EXIT_OK, interrupted_exit
from aebcheck.cli.common import (
    capped_jobs,
    check_out_dir,
    console,
    executor_option,
    fmt_rate,
    parse_sets,
    scheduler_option,
    stderr_console,
    verdict_cell,
)
from aebcheck.errors import FileError, Interruption
from aebcheck.files import write_file
from aebcheck.limits import JOBS_PER_CORE, MAX_RUNS
from aebcheck.model.types import MAX_SEED

if TYPE_CHECKING:
    from aebcheck.levers.sweep import ConfigurationResult


def sweep_table(results: list[ConfigurationResult], paths: list[str], title: str):
    """Rows per configuration: lever values, each ECREQ's rate, interval and verdict, for a
    model with a test matrix the cases that do not pass, and the overall verdict."""
    from rich.table import Table

    from aebcheck.analysis.verdicts import decides

    table = Table(title=title, title_justify="left")
    for path in paths:
        table.add_column(".".join(path.split(".")[-2:]))
    ecreqs = [o.id for o in results[0].outcomes if decides(o.level)] if results else []
    for rid in ecreqs:
        table.add_column(rid, justify="right")
    matrix = bool(results and results[0].cases)
    if matrix:
        table.add_column("Test cases")
    table.add_column("Verdict")
    for r in results:
        cells = [v.text for _, v in r.configuration.values]
        for rid in ecreqs:
            d = r.outcome(rid).decision
            lo, hi = d.interval
            cells.append(f"{fmt_rate(d.violation_rate)} [{fmt_rate(lo)}, {fmt_rate(hi)}] {verdict_cell(d.verdict)}")
        if matrix:
            cells.append(cases_cell(r))
        cells.append(verdict_cell(r.verdict))
        table.add_row(*cells)
    return table


def cases_cell(r: ConfigurationResult) -> str:
    """The test cases of a configuration: ``all 5 pass``, or each case that does not
    pass with its verdict and the requirements that do not pass in it."""
    if not r.failing_cases:
        return f"all {len(r.cases)} pass"
    return "; ".join(
        f"{c.id} {verdict_cell(c.verdict)} ({', '.join(o.id for o in c.outcomes if o.decision.verdict != 'pass')})"
        for c in r.cases
        if c.verdict != "pass"
    )


def sweep(
    model: Path = typer.Argument(..., help="The model YAML file."),
    vary: list[str] = typer.Option(
        ...,
        "--vary",
        metavar="PATH=VALUES",
        help="A lever and its values: PATH=V1,V2,... or ranges LO..HI:STEP, e.g. "
        "functions.data_acquisition.activation.periodic.frequency=10Hz..20Hz:2.5Hz "
        "(repeatable: the grid of every combination).",
    ),
    runs: int | None = typer.Option(
        None, "--runs", "-n", min=1, max=MAX_RUNS, help="Runs per configuration [default: the model's simulation.runs]."
    ),
    seed: int | None = typer.Option(
        None, "--seed", "-s", min=0, max=MAX_SEED, help="Seed of every configuration [default: the model's]."
    ),
    jobs: int | None = typer.Option(
        None,
        "--jobs",
        "-j",
        min=1,
        help=f"Workers (local processes, or LocalCluster workers) [default: the available cores; "
        f"at most {JOBS_PER_CORE} x them].",
    ),
    executor: str = executor_option(),
    scheduler: str | None = scheduler_option(),
    sets: list[str] = typer.Option(
        [],
        "--set",
        metavar="PATH=VALUE",
        help="Override a model value in every configuration (repeatable; default: none).",
    ),
    out: Path = typer.Option(Path("sweep"), "--out", "-o", help="Directory of sweep.json and the sweep dossier."),
    json_out: str | None = typer.Option(
        None, "--json", metavar="FILE", help="Where to write sweep.json; '-' for stdout (default: OUT/sweep.json)."
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress lines and no table."),
    fail_on_noncompliant: bool = typer.Option(
        False,
        "--fail-on-noncompliant",
        help="Exit 1 when a configuration does not pass (a fail or an inconclusive verdict of an ECREQ "
        "or a test case), to gate CI.",
    ),
) -> None:
    """Run MODEL for every combination of the lever values and judge each configuration.

    Every configuration uses the same seed (common random numbers). Exit code:
    0 the sweep completed (with --fail-on-noncompliant: and every configuration
    passes), 1 with --fail-on-noncompliant a configuration does not pass, 2 bad
    input, 130 interrupted (no file written).
    """
    from aebcheck.analysis import created_timestamp
    from aebcheck.levers.document import dumps, sweep_document
    from aebcheck.levers.executors import make_executor
    from aebcheck.levers.grid import parse_lever
    from aebcheck.levers.sweep import SweepInterrupted, execute_sweep, make_sweep, prepare_sweep
    from aebcheck.report.sweep import owned as sweep_files
    from aebcheck.sim.montecarlo import shutdown_pool

    err = stderr_console()
    created_timestamp()  # a malformed SOURCE_DATE_EPOCH fails before any simulation
    levers = [parse_lever(spec) for spec in vary]
    check_out_dir(str(out), sweep_files)
    with interrupted_exit("while loading the model and its configurations"):
        plan = prepare_sweep(str(model), levers, parse_sets(sets))
    if not quiet:
        from aebcheck.cli.common import note_engine_only

        note_engine_only(plan.base, err)
    n = runs if runs is not None else plan.base.simulation.runs
    s = seed if seed is not None else plan.base.simulation.seed
    view = console(stderr=json_out == "-")  # stdout stays pure JSON with --json -
    paths = [lever.path for lever in levers]
    title = f"{plan.base.name}: {n} runs per configuration, seed {s} (common random numbers)"

    def progress(result, total: int) -> None:
        if not quiet:
            cases = f" (test cases not passing: {', '.join(result.failing_cases)})" if result.failing_cases else ""
            err.print(
                f"[{result.configuration.index + 1}/{total}] {result.configuration.label}: "
                f"{verdict_cell(result.verdict)}{cases}",
                highlight=False,
            )

    jobs = capped_jobs(jobs, err, remote=scheduler is not None)
    pool = make_executor(executor, jobs=jobs, scheduler=scheduler)
    interrupted = False
    try:
        done = execute_sweep(plan, runs=n, seed=s, executor=pool, jobs=jobs, on_result=progress)
    except SweepInterrupted as exc:
        interrupted = True
        partial = make_sweep(plan, n, s, exc.completed)
    finally:
        shutdown_pool(pool)  # after Ctrl-C: held chunks finish, a second Ctrl-C stops them
    if interrupted:
        if partial.results:
            (view if not quiet else err).print(sweep_table(list(partial.results), paths, "PARTIAL " + title))
        raise Interruption(
            f"interrupted: PARTIAL sweep, {len(partial.results)} of {len(plan.configurations)} "
            "configurations; no file written"
        )
    if not quiet:
        view.print(sweep_table(list(done.results), paths, title))
    doc = sweep_document(done)
    write_outputs(doc, dumps(doc), out, json_out)
    if not quiet:
        err.print(f"sweep dossier: {out / 'sweep.html'}, {out / 'sweep.md'}", markup=False)
    failing = [r.configuration.label for r in done.results if r.verdict != "pass"]
    if fail_on_noncompliant and failing:
        if not quiet:
            cases = sum(1 for r in done.results if r.failing_cases)
            err.print(
                f"not passing: {len(failing)} of {len(done.results)} configurations"
                + (f" ({cases} with a test case that does not pass)" if done.test_cases else ""),
                markup=False,
            )
        raise typer.Exit(EXIT_FAIL)
    raise typer.Exit(EXIT_OK)


def write_outputs(doc: dict, text: str, out: Path, json_out: str | None) -> None:
    """sweep.json (to FILE or stdout, else into OUT) and the dossier as the directory OUT,
    replaced whole; an unusable directory (``OutDirError``) or file (``FileError``) is exit 2."""
    from aebcheck.report import sweep as dossier

    try:
        if json_out == "-":
            sys.stdout.write(text)
            sys.stdout.flush()
        elif json_out:
            write_file(Path(json_out), text)
        dossier.write(doc, out, None if json_out else text)
    except OSError as exc:
        raise FileError(f"cannot write the sweep outputs: {exc.strerror or exc}") from None


def register(app: typer.Typer) -> None:
    app.command("sweep")(sweep)
