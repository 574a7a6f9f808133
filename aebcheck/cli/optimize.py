"""``aebcheck optimize MODEL --lever PATH --range LO..HI``: the least (or most) a lever
may be for every ECREQ (and every test case of a model with a test matrix) to pass, by
bisection with adaptive runs.

Prints each evaluated point, the evidence at the found value and at its
neighbour, the monotonicity check and one sentence with the answer; with
``--json`` writes the search (``kind: optimize`` of ``schemas/sweep.schema.json``).
Exit code: 0 a passing value was found on evidence that is monotone in the
lever, 1 no value in the range passes or the evidence is not monotone, 2 bad
input, 130 interrupted.
"""

from __future__ import annotations

from pathlib import Path

import typer
from rich.console import Console

from aebcheck.cli import EXIT_FAIL, EXIT_OK, interrupted_exit
from aebcheck.cli.common import (
    capped_jobs,
    console,
    executor_option,
    fmt_rate,
    parse_sets,
    scheduler_option,
    stderr_console,
    verdict_cell,
    write_output,
)
from aebcheck.errors import Interruption, UsageError
from aebcheck.limits import JOBS_PER_CORE, MAX_RUNS
from aebcheck.model.types import MAX_SEED


def evidence_table(opt, title: str):
    """Every constrained requirement at the found value and at its neighbour."""
    from rich.table import Table

    table = Table(title=title, title_justify="left")
    table.add_column("Id")
    columns = [
        (label, opt.evidence[i])
        for label, i in (
            ("at " + (opt.found.text if opt.found else "?"), opt.boundary.found),
            ("at neighbour " + (opt.neighbour.text if opt.neighbour else "?"), opt.boundary.neighbour),
        )
        if i is not None and i in opt.evidence
    ]
    for label, _ in columns:
        table.add_column(label)
    ids = list(dict.fromkeys((o.id, o.level) for _, result in columns for o in result.outcomes))
    for rid, level in ids:
        cells = [rid + (" (budget)" if level == "budget" else "")]
        for _, result in columns:
            cells.append(_cell(next((o for o in result.outcomes if o.id == rid), None)))
        table.add_row(*cells)
    # a model with a test matrix: a row per (case, requirement), the case's own Monte Carlo
    cells_of = [{(c.id, o.id): (c, o) for c in result.cases for o in c.outcomes} for _, result in columns]
    for case, rid in dict.fromkeys(key for by in cells_of for key in by):
        row = [f"test case {case}: {rid}"]
        for by in cells_of:
            row.append(_cell(by[case, rid][1] if (case, rid) in by else None))
        table.add_row(*row)
    return table


def _cell(o) -> str:
    """One requirement's evidence at a point; ``-`` when the point was decided without it
    (an exact ECREQ failed there)."""
    if o is None:
        return "-"
    d = o.decision
    lo, hi = d.interval
    count = "exact" if o.method == "exact" else f"{d.violations}/{d.runs}"
    rate = f"{fmt_rate(d.violation_rate)} [{fmt_rate(lo)}, {fmt_rate(hi)}]"
    return f"{count} = {rate} {verdict_cell(d.verdict)}"


def print_optimum(opt, view: Console) -> None:
    b = opt.boundary
    if opt.evidence and b.found is not None:
        view.print(evidence_table(opt, f"Evidence ({opt.path})"))
    view.print(
        f"evaluations: {opt.evaluations} ({sum(1 for p in b.points if p.runs == 0)} exact), runs simulated: "
        f"{opt.total_runs}"
        + (f" (the model and its {len(opt.test_cases)} test cases)" if opt.test_cases else "")
        + f" (seed {opt.seed}, common random numbers)",
        highlight=False,
    )
    if b.monotone:
        view.print("monotonicity: the verdicts of the evaluated points are ordered along the lever", highlight=False)
    else:
        view.print(
            "[bold red]monotonicity does NOT hold[/] on the evaluated points: the lever is not "
            "monotone here, and bisection may have missed passing values",
            highlight=False,
        )
    view.print(opt.statement(), markup=False, highlight=False)


def optimize(
    model: Path = typer.Argument(..., help="The model YAML file."),
    lever: str = typer.Option(
        ...,
        "--lever",
        metavar="PATH",
        help="The lever's model path, e.g. functions.data_acquisition.activation.periodic.frequency.",
    ),
    range_: str = typer.Option(
        ..., "--range", metavar="LO..HI", help="The values to search, e.g. 10Hz..20Hz (or LO..HI:STEP)."
    ),
    goal: str = typer.Option(
        "min", "--goal", help="min: the smallest passing value (the lever helps as it grows); max: the largest."
    ),
    runs: int = typer.Option(2000, "--runs", "-n", min=1, max=MAX_RUNS, help="Runs of a first evaluation at a value."),
    max_runs: int | None = typer.Option(
        None,
        "--max-runs",
        min=1,
        max=MAX_RUNS,
        help=f"Cap of the adaptive runs at an inconclusive value [default: 16 x --runs, at most {MAX_RUNS}].",
    ),
    tolerance: str | None = typer.Option(
        None, "--tolerance", metavar="STEP", help="Step between candidate values, e.g. 0.5Hz [default: (HI-LO)/64]."
    ),
    seed: int | None = typer.Option(
        None, "--seed", "-s", min=0, max=MAX_SEED, help="Seed of every evaluation [default: the model's]."
    ),
    jobs: int | None = typer.Option(
        None, "--jobs", "-j", min=1, help=f"Workers [default: the available cores; at most {JOBS_PER_CORE} x them]."
    ),
    executor: str = executor_option(),
    scheduler: str | None = scheduler_option(),
    sets: list[str] = typer.Option(
        [],
        "--set",
        metavar="PATH=VALUE",
        help="Override a model value at every evaluation (repeatable; default: none).",
    ),
    json_out: str | None = typer.Option(
        None, "--json", metavar="FILE", help="Write the search as JSON; '-' for stdout (default: none)."
    ),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="Only the answer."),
    method: str = typer.Option(
        "mc",
        "--method",
        help="mc (every point simulated) or exact (the ECREQs with an exact probability decided by it "
        "without simulating; the others by the Monte Carlo at the found value).",
    ),
) -> None:
    """Find the smallest (--goal min) or largest (--goal max) value of a lever for
    which every ECREQ of MODEL passes (and every test case, each its own Monte Carlo)."""
    from aebcheck.analysis import created_timestamp
    from aebcheck.levers.document import dumps, optimize_document
    from aebcheck.levers.executors import make_executor
    from aebcheck.levers.grid import parse_lever
    from aebcheck.levers.optimize import candidates
    from aebcheck.levers.optimize import optimize as search
    from aebcheck.model import load_model
    from aebcheck.sim import Interrupted
    from aebcheck.sim.montecarlo import shutdown_pool

    err = stderr_console()
    created_timestamp()  # a malformed SOURCE_DATE_EPOCH fails before any simulation
    if goal not in ("min", "max"):
        raise UsageError(f"--goal must be min or max, got {goal!r}")
    if method not in ("exact", "mc"):
        raise UsageError(f"--method must be exact or mc, got {method!r}")
    cap = max_runs if max_runs is not None else min(16 * runs, MAX_RUNS)
    if cap < runs:
        raise UsageError(f"--max-runs ({cap}) must be at least --runs ({runs})")
    parse_lever(f"{lever}=0")  # the path's syntax
    values = candidates(range_, tolerance)
    base_sets = parse_sets(sets)
    # load both ends first: a bad path or value fails before any simulation
    with interrupted_exit("while loading the model"):
        for v in (values[0], values[-1]):
            loaded = load_model(model, overrides={**base_sets, lever: v.text})
    if not quiet:
        from aebcheck.cli.common import note_engine_only

        note_engine_only(loaded, err)
    view = console(stderr=json_out == "-")

    def progress(value, result) -> None:
        if not quiet:
            how = f"{result.runs} runs" if result.runs else "exact"
            cases = f" (test cases not passing: {', '.join(result.failing_cases)})" if result.failing_cases else ""
            err.print(f"{lever}={value.text}: {how} -> {verdict_cell(result.verdict)}{cases}", highlight=False)

    jobs = capped_jobs(jobs, err, remote=scheduler is not None)
    pool = make_executor(executor, jobs=jobs, scheduler=scheduler)
    interrupted = False
    try:
        opt = search(
            str(model),
            lever,
            values,
            goal="max" if goal == "max" else "min",
            runs=runs,
            max_runs=cap,
            seed=seed,
            executor=pool,
            jobs=jobs,
            base_overrides=base_sets,
            on_point=progress,
            method="exact" if method == "exact" else "mc",
        )
    except (Interrupted, KeyboardInterrupt):
        interrupted = True
    finally:
        shutdown_pool(pool)  # after Ctrl-C: held chunks finish, a second Ctrl-C stops them
    if interrupted:
        raise Interruption("interrupted: the search did not finish; no file written")
    if quiet:
        view.print(opt.statement(), markup=False, highlight=False)
    else:
        print_optimum(opt, view)
    if json_out:
        write_output(json_out, dumps(optimize_document(opt)))
    raise typer.Exit(EXIT_OK if opt.found is not None and opt.boundary.monotone else EXIT_FAIL)


def register(app: typer.Typer) -> None:
    app.command("optimize")(optimize)
