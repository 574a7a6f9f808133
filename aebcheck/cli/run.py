"""``aebcheck run MODEL [--out DIR]``: simulate, judge every requirement, print the
verdicts, write the dossier (``--out DIR``, default ``reports/<model name>/``) with
its results.json, or only the results with ``--json``; the exit code says whether
the model complies.

The command is a pipeline of reusable steps: :func:`load` (model),
:func:`execute` (simulation and analysis -> ``Results``), :func:`print_results`
(terminal), :func:`write_output` and :func:`write_dossier_into` (files),
:func:`exit_code`. Further outputs (a dossier) only need the ``Results`` that :func:`execute` returns.
"""

from __future__ import annotations

import concurrent.futures as cf
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console

from aebcheck.cli import EXIT_FAIL, EXIT_OK, interrupted_exit
from aebcheck.cli.common import (
    capped_jobs,
    check_out_dir,
    console,
    executor_option,
    fmt_rate,
    load,
    parse_sets,
    scheduler_option,
    show_progress,
    stderr_console,
    verdict_cell,
    write_dossier_into,
    write_output,
)
from aebcheck.errors import Interruption, UsageError
from aebcheck.limits import JOBS_PER_CORE, MAX_RUNS
from aebcheck.model.types import MAX_SEED
from aebcheck.report.writers import DEFAULT, SHIPPED, advertised

if TYPE_CHECKING:  # the layers are imported when the command runs: a fast --help
    from aebcheck.analysis import Results
    from aebcheck.analysis.analytic import AnalyticReport
    from aebcheck.analysis.methods import Method
    from aebcheck.model.types import Model


def execute(
    model: Model,
    *,
    runs: int,
    seed: int,
    jobs: int | None = None,
    progress: bool = False,
    err: Console | None = None,
    overrides: dict[str, str] | None = None,
    created: str | None = None,
    method: Method = "auto",  # analysis.methods.DEFAULT_METHOD (not imported: a fast --help)
    rare: bool = False,
    executor: cf.Executor | None = None,
) -> Results | None:
    """Simulate ``runs`` runs, analyse them and add the analytic evaluation (cheap,
    no simulation) with its cross-check; ``method`` says which evidence decides each
    requirement, ``rare`` adds importance sampling where no exact value decides
    (``docs/statistics.md``, "Methods"). ``jobs`` and ``executor`` (local processes by
    default, or e.g. Dask) change only the speed: the runs' random streams depend on
    the seed and the run index alone, so the Results are identical for every ``jobs``.
    A model with test cases gets one Monte Carlo per case (``test_cases``).
    On Ctrl-C the returned Results hold the completed runs with ``partial`` True
    (None if none completed)."""
    from aebcheck.sim import Interrupted

    err = err or stderr_console()
    opts = dict(seed=seed, runs_requested=runs, overrides=overrides, created=created)
    try:
        batch = _simulate(model, runs, seed, jobs, progress, err, "simulating", executor)
    except Interrupted as exc:
        return _partial(model, exc, opts)
    results = _judge(model, batch, err, opts, method, rare, jobs, executor)
    if model.test_cases:
        from aebcheck.analysis.matrix import with_cases

        results = with_cases(results, run_cases(model, runs, seed, jobs, progress, err))
    return results


def _simulate(
    model: Model,
    runs: int,
    seed: int,
    jobs: int | None,
    progress: bool,
    err: Console,
    label: str,
    executor: cf.Executor | None = None,
):
    """The batch of ``runs`` runs (on ``executor`` if given), with a transient progress
    bar on ``err`` if ``progress``."""
    from aebcheck.sim import simulate

    if not progress:
        return simulate(model, runs, seed, jobs=jobs, executor=executor)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (TextColumn(label, markup=False), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress(*columns, console=err, transient=True) as bar:
        task = bar.add_task("runs", total=runs)
        return simulate(
            model, runs, seed, jobs=jobs, executor=executor, progress=lambda done: bar.update(task, completed=done)
        )


def run_cases(model: Model, runs: int, seed: int, jobs: int | None, progress: bool, err: Console) -> tuple:
    """The test matrix: each case's Monte Carlo (the same runs and seed) judged by its
    requirements (:mod:`aebcheck.analysis.matrix`). A Ctrl-C stops it (exit 130, no file)."""
    from aebcheck.analysis.matrix import judge_cases

    return judge_cases(
        model, lambda variant, case: _simulate(variant, runs, seed, jobs, progress, err, f"test case {case.id}"), seed
    )


def _judge(
    model: Model,
    batch,
    err: Console,
    opts: dict,
    method: Method,
    rare: bool = False,
    jobs: int | None = None,
    executor: cf.Executor | None = None,
) -> Results:
    """The simulated runs analysed, with the analytic evaluation beside them (and, with
    ``rare``, importance sampling where no exact value decides); a Ctrl-C in any step
    exits 130 saying which (nothing is written yet)."""
    from aebcheck.analysis import judge

    with interrupted_exit("during the analytic evaluation"):
        analytic = _analytic(model, err)
    decisions = None
    if rare:
        from aebcheck.analysis.rare import candidates, crosschecked, importance_decision

        decisions = {}
        with interrupted_exit("during the importance sampling"):
            for rid in candidates(model, analytic, method):
                decision, note = importance_decision(
                    model, rid, opts["seed"], opts["runs_requested"], executor=executor, jobs=jobs
                )
                if decision is not None:
                    decisions[rid] = decision
                else:
                    err.print(f"note: {note}", markup=False)
            decisions, notes = crosschecked(model, batch, decisions)  # the plain runs must not contradict it
            for note in notes:
                err.print(f"note: {note}", markup=False)
    with interrupted_exit("while judging the runs"):
        return judge(model, batch, analytic=analytic, method=method, rare=decisions, **opts)


def _analytic(model: Model, err: Console) -> AnalyticReport | None:
    """The analytic evaluation; None (with a warning) if it fails, since it
    only cross-checks the simulation and must not keep the verdicts from being written."""
    from aebcheck.analysis.analytic import not_computed
    from aebcheck.analysis.assemble import analytic_data

    try:
        report = analytic_data(model)
    except Exception as exc:  # noqa: BLE001 - a defect there must not cost the run
        err.print(
            f"warning: analytic evaluation failed ({type(exc).__name__}: {exc}); results and dossier omit it",
            markup=False,
        )
        return None
    for line in not_computed(report):  # over the analysis's work bound; the rest of it stands
        err.print(f"note: analytic evaluation: {line}", markup=False)
    return report


def _partial(model: Model, exc, opts: dict) -> Results | None:
    from aebcheck.analysis import judge

    batch = getattr(exc, "partial", None)
    if batch is None or batch.runs == 0:
        return None
    with interrupted_exit("while judging the completed runs"):
        return judge(model, batch, partial=True, **opts)


#: the --out and --format help, from the registry of output formats
OUT_HELP = (
    f"Write the dossier into DIR: {', '.join(f for w in SHIPPED for f in w.files)} "
    "(default without --json: reports/<model name>)."
)
JUNIT_PREFIX_HELP = (
    "Prefix of the junit.xml suite and classnames (PREFIX.<model name>), to keep the tests of two "
    "models or --set variants apart in one pipeline (default: none)."
)
FORMAT_HELP = f"With --out: comma-separated outputs among {', '.join(advertised())} (default: {','.join(DEFAULT)})."


def _warn_other_model(out: str, model: Model, err: Console) -> None:
    """A warning when the default directory ``out`` holds the dossier of another model
    file with the same ``name:`` (it is replaced whole, as any earlier dossier)."""
    import os

    from aebcheck.analysis.resultsfile import read_results_json

    try:
        previous = read_results_json(Path(out) / "results.json")["model"]["path"]
    except Exception:  # noqa: BLE001 - no readable earlier dossier there: nothing to warn about
        return
    if isinstance(previous, str) and os.path.realpath(previous) != os.path.realpath(model.source):
        err.print(
            f"warning: {out} holds the dossier of {previous}, another model named {model.name!r}; "
            f"this run replaces it (give --out DIR to keep both)",
            markup=False,
        )


def exit_code(results: Results, allow_inconclusive: bool) -> int:
    """0 when every requirement passes (inconclusive too with ``allow_inconclusive``), else 1."""
    return EXIT_OK if results.compliant(allow_inconclusive) else EXIT_FAIL


def run(
    model: Path = typer.Argument(..., help="The model YAML file."),
    runs: int | None = typer.Option(
        None, "--runs", "-n", min=1, max=MAX_RUNS, help="Monte Carlo runs (default: the model's simulation.runs)."
    ),
    seed: int | None = typer.Option(
        None, "--seed", "-s", min=0, max=MAX_SEED, help="Seed (default: the model's simulation.seed)."
    ),
    jobs: int | None = typer.Option(
        None,
        "--jobs",
        "-j",
        min=1,
        help=f"Worker processes (default: the available cores; at most {JOBS_PER_CORE} x them); "
        "the results are the same for any number.",
    ),
    sets: list[str] = typer.Option(
        [],
        "--set",
        metavar="PATH=VALUE",
        help="Override a model value by dotted path, e.g. simulation.runs=500 (repeatable; default: none).",
    ),
    json_out: str | None = typer.Option(
        None,
        "--json",
        metavar="FILE",
        help="Where to write the results JSON; '-' for stdout (default: only in the dossier directory).",
    ),
    out: str | None = typer.Option(None, "--out", metavar="DIR", help=OUT_HELP),
    formats: str | None = typer.Option(None, "--format", metavar="LIST", help=FORMAT_HELP),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar and no verdict table (errors only)."),
    allow_inconclusive: bool = typer.Option(
        False,
        "--allow-inconclusive",
        help="Count inconclusive verdicts as passing for the exit code (and the JUnit: skipped, not failed).",
    ),
    junit_prefix: str = typer.Option("", "--junit-prefix", metavar="TEXT", help=JUNIT_PREFIX_HELP),
    method: str = typer.Option(
        "auto",
        "--method",
        help="Which evidence decides: auto (an exact probability from analyze, +- its error bound, where the "
        "Monte Carlo is inconclusive and agrees with it), exact (the exact probability wherever there is one) "
        "or mc (the Monte Carlo alone). The Monte Carlo always runs as the cross-check.",
    ),
    rare: bool = typer.Option(
        False,
        "--rare",
        help="Importance sampling (bias by the cross-entropy method) for the requirements no exact value decides.",
    ),
    executor: str = executor_option(),
    scheduler: str | None = scheduler_option(),
) -> None:
    """Simulate MODEL, judge its requirements and budgets, write the homologation
    dossier (default: reports/<model name>/) and the results JSON.

    Exit code: 0 every requirement passes, 1 one fails or is inconclusive,
    2 bad model or usage, 130 interrupted (statistics of the completed runs are
    printed, marked PARTIAL; no file is written).
    """
    from aebcheck.analysis import created_timestamp
    from aebcheck.analysis.methods import METHODS
    from aebcheck.levers.executors import make_executor
    from aebcheck.report import parse_formats
    from aebcheck.report.junit import check_prefix
    from aebcheck.sim.montecarlo import shutdown_pool

    err = stderr_console()
    check_prefix(junit_prefix)
    created = created_timestamp()  # a malformed SOURCE_DATE_EPOCH fails before any simulation
    if method not in METHODS:
        raise UsageError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    if executor != "dask" and scheduler is not None:
        raise UsageError("--scheduler needs --executor dask")
    if executor not in ("local", "dask"):
        raise UsageError(f"--executor must be local or dask, got {executor!r}")
    chosen = parse_formats(formats) if formats is not None else None
    if chosen is not None and out is None:
        raise UsageError("--format needs --out DIR")
    if out is not None:
        check_out_dir(out)
    overrides = parse_sets(sets)
    loaded = load(model, overrides)
    if out is None and json_out is None:  # the CI job: `aebcheck run model.yaml` writes the dossier
        out = str(Path("reports") / loaded.name)  # the name's pattern keeps it inside reports/
        check_out_dir(out)
        _warn_other_model(out, loaded, err)
    n = runs if runs is not None else loaded.simulation.runs
    s = seed if seed is not None else loaded.simulation.seed
    if not quiet:
        from aebcheck.cli.common import note_engine_only

        note_engine_only(loaded, err)
    jobs = capped_jobs(jobs, err, remote=scheduler is not None)
    # local: the simulation's own pool (inline for --jobs 1), as before; dask: one executor for every step
    pool = make_executor("dask", jobs=jobs, scheduler=scheduler) if executor == "dask" else None
    try:
        results = execute(
            loaded,
            runs=n,
            seed=s,
            jobs=jobs,
            progress=show_progress(quiet),
            err=err,
            overrides=overrides,
            created=created,
            method=method,  # checked against METHODS above
            rare=rare,
            executor=pool,
        )
    finally:
        if pool is not None:
            shutdown_pool(pool)
    con = console(stderr=json_out == "-")  # stdout stays pure JSON with --json -
    if results is None:
        raise Interruption(
            "interrupted before any run completed (or by a second Ctrl-C, which keeps none); no file written"
        )
    if results.partial:
        print_results(results, con if not quiet else err)
        raise Interruption(
            f"interrupted: PARTIAL results of {results.runs} of {results.runs_requested} runs; no file written"
        )
    if not quiet:
        print_results(results, con)
    if out is not None:
        write_dossier_into(results, out, chosen, junit_prefix=junit_prefix, allow_inconclusive=allow_inconclusive)
    if json_out is not None:
        write_output(json_out, results.to_json())
    raise typer.Exit(exit_code(results, allow_inconclusive))


# --- terminal view ----------------------------------------------------------------------


#: how the terminal names the method that decided a verdict (``MethodDecision.method``)
METHOD_LABEL = {"exact": "exact", "importance-sampling": "importance sampling"}


def _table(title: str, rows, caption: str | None = None, methods: bool = False, what: str = "Runs"):
    """The verdict table (``what``: what a row of the statistics is, ``Instances`` for
    recorded traces); ``methods`` adds the column that says which evidence decided
    each verdict (``--method``, ``--rare``): there Rate and CI are the deciding estimate
    and interval, Runs and Violations the Monte Carlo's (the cross-check)."""
    from rich.table import Table

    table = Table(title=title, caption=caption, title_justify="left", caption_justify="left")
    right = (what, "Violations", "Rate", "CI", "Limit")
    names = ("Id", "Constraint", what, "Violations", "Rate", "CI", "Limit", "Verdict") + (
        ("Decided by",) if methods else ()
    )
    for name in names:
        table.add_column(name, justify="right" if name in right else "left")
    for r in rows:
        violations = f"{r.violations}" + (f" ({r.missing} missing)" if r.missing else "")
        d = r.decision
        limit = r.max_violation_rate
        rate, (lo, hi) = (r.violation_rate, r.interval) if d is None else (d.estimate, d.interval)
        if d is not None and d.error_bound is not None:
            ci = f"[{fmt_rate(lo, limit)}, {fmt_rate(hi, limit)}] (+- {d.error_bound:.1e})"
        else:
            confidence = r.confidence if d is None else d.confidence
            ci = f"[{fmt_rate(lo, limit)}, {fmt_rate(hi, limit)}] @{confidence * 100:g} %"
        verdict = verdict_cell(r.verdict)
        if r.verdict == "inconclusive" and d is None:
            verdict += (
                f" (~{r.runs_to_decide} {what.lower()} to decide)"
                if r.runs_to_decide
                else " (undecidable at this rate)"
            )
        cells = [r.id, r.constraint.formal, str(r.runs), violations, fmt_rate(rate, limit), ci]
        cells += ["<= " + fmt_rate(r.max_violation_rate), verdict]
        if methods:
            cells.append("Monte Carlo" if d is None else METHOD_LABEL.get(d.method, d.method))
        table.add_row(*cells)
    return table


#: the bias entries shown by name only (their parts' or values' probabilities are in the dossier)
GROUPED = (("phase ", " part "), ("execution ", " part "), ("execution ", " value "))


def bias_summary(bias: Mapping[str, float]) -> list[str]:
    """The bias for the terminal: each tilted bin with its value, then each biased phase
    and execution time by its name (``phase <function>``, ``execution <name>``)."""
    names: set[str] = set()
    plain = []
    for k, v in bias.items():
        grouped = [k.split(sep)[0] for prefix, sep in GROUPED if k.startswith(prefix) and sep in k]
        if grouped:
            names.add(grouped[0])
        else:
            plain.append(f"{k} {v:.4g}")
    return plain + sorted(names)


def method_lines(results: Results) -> list[str]:
    """One line per entry that a method other than the plain Monte Carlo decided: the
    deciding evidence and what the Monte Carlo alone says (its cross-check); and a note
    per conclusive Monte Carlo verdict that ``auto`` kept although its exact value (which
    agrees with it) gives the other one (:func:`aebcheck.analysis.methods.overruled`)."""
    lines = [
        f"note: {r.id}: {r.verdict} by the Monte Carlo ({r.violations} of {r.runs} runs, limit "
        f"{r.max_violation_rate:g}); its exact probability {c.exact:.4g} +- {c.error_bound:.1e} gives "
        f"{other}, which --method exact decides by"
        for r, c, other in results.overruled()
    ]
    for r in (*results.requirements, *results.budgets):
        d = r.decision
        if d is None:
            continue
        mc = f"the Monte Carlo alone: {d.monte_carlo}, {r.violations} of {r.runs} runs"
        if d.error_bound is not None:
            lines.append(
                f"{r.id}: {r.verdict} by the exact probability {d.estimate:.4g} +- {d.error_bound:.1e} "
                f"(limit {r.max_violation_rate:g}; {mc})"
            )
        else:
            bias = ", ".join(bias_summary(d.bias))
            lines.append(
                f"{r.id}: {r.verdict} by importance sampling {d.estimate:.4g} [{d.interval[0]:.3g}, "
                f"{d.interval[1]:.3g}] @{(d.confidence or 0) * 100:g} %, {d.hits} of {d.runs} weighted runs "
                f"violate, ESS {d.ess:.0f}, bias {bias or 'none'} (limit {r.max_violation_rate:g}; {mc})"
                + (f"; {d.note}" if d.note else "")
            )
    return lines


def _matrix(results: Results):
    """The test matrix: one row per (case, requirement)."""
    from rich.table import Table

    table = Table(title="Test matrix (a Monte Carlo per case)", title_justify="left")
    for name in ("Case", "Scenario", "Requirement", "Constraint", "Violations", "CI", "Limit", "Verdict"):
        table.add_column(name, justify="right" if name in ("Violations", "CI", "Limit") else "left")
    for c in results.test_cases:
        for k, v in enumerate(c.requirements):
            lo, hi = v.interval
            table.add_row(
                c.id if k == 0 else "",
                c.scenario if k == 0 else "",
                v.requirement,
                v.formal,
                f"{v.violations} of {v.runs}",
                f"[{fmt_rate(lo)}, {fmt_rate(hi)}] @{v.confidence * 100:g} %",
                "<= " + fmt_rate(v.max_violation_rate),
                verdict_cell(v.verdict),
            )
    return table


def root_cause_lines(results: Results, top: int = 3) -> list[str]:
    """One line per requirement that did not pass and each of its ``top``
    positively associated budgets."""
    lines = []
    for req in (r for r in results.requirements if r.verdict != "pass"):
        causes = [
            rc
            for rc in results.root_causes
            if rc.requirement == req.id and rc.both > 0 and rc.lift is not None and rc.lift > 1.0
        ][:top]
        if not causes:
            lines.append(f"{req.id} ({req.verdict}): no budget violation goes with its violations")
            for sep in [x for x in results.separations if x.requirement == req.id][:top]:
                lines.append(
                    f"{req.id} ({req.verdict}): {sep.input} separates violating from passing runs: "
                    f"KS distance {sep.ks:.3f} (5 % critical value {sep.critical:.3f}), median "
                    f"{sep.violating_median:.6g} vs {sep.passing_median:.6g} {sep.unit}"
                )
        for rc in causes:
            otherwise = (
                ""
                if rc.p_budget_given_no_violation is None
                else f", vs {fmt_rate(rc.p_budget_given_no_violation)} of the other runs"
            )
            lines.append(
                f"{req.id} ({req.verdict}): {rc.budget} violated in "
                f"{fmt_rate(rc.p_budget_given_violation or 0.0)} of its violations "
                f"({rc.both} of {rc.requirement_violations}){otherwise}; lift {rc.lift:.2f}"
            )
    return lines


def crosscheck_lines(results: Results) -> list[str]:
    """The analytic cross-check: one summary line, and one error line (red) per exact
    probability outside the simulated rate's interval."""
    checks = results.crosscheck
    if not checks:
        return []
    conf = f"{checks[0].confidence * 100:g} %"
    bad = [c for c in checks if not c.agrees]
    lines = [
        f"Analytic cross-check: {len(checks) - len(bad)} of {len(checks)} exact violation probabilities "
        f"inside the simulated rate's {conf} Clopper-Pearson interval"
    ]
    for c in bad:
        lo, hi = c.interval
        lines.append(
            f"[bold red]ERROR[/]: {c.requirement}: exact {fmt_rate(c.exact)} outside the simulated "
            f"[{fmt_rate(lo)}, {fmt_rate(hi)}] @{conf} ({c.violations} of {c.runs} runs)"
        )
    return lines


def print_results(results: Results, console: Console) -> None:
    """The verdict tables (requirements, then budgets), the paragraphs, the root causes,
    the cross-check and the counterexamples."""
    from aebcheck.report.commands import replay_command

    if results.partial:
        console.print(
            f"[bold yellow]PARTIAL[/]: {results.runs} of {results.runs_requested} runs completed (interrupted)"
        )
    head = f"{results.model.name}: {results.runs} runs, seed {results.seed}"
    if results.evidence is not None:  # aebcheck check: the rows are chain instances in recordings
        head = f"{results.model.name}: {results.runs} chain instances in {len(results.evidence.traces)} recorded traces"
    what = "Runs" if results.evidence is None else "Instances"
    # which evidence decided each verdict; a recording's instances are counted, never integrated
    methods = results.evidence is None
    if methods:
        head += f", --method {results.method}" + (" --rare" if results.rare else "")
    console.print(_table(f"Requirements ({head})", results.requirements, methods=methods, what=what))
    console.print(
        _table(
            "Budgets (white-box diagnostics; they do not decide compliance)",
            results.budgets,
            methods=methods,
            what=what,
        )
    )
    for line in method_lines(results):
        console.print(line, markup=False, highlight=False, soft_wrap=True)
    # Lines below the tables are never wrapped (soft_wrap): a reader greps them and copies
    # the replay command, whatever the terminal's width or the checkout's path.
    for p in results.paragraphs:
        ids = ", ".join(p.requirements + tuple(f"test case {c}" for c in p.test_cases)) or "no ECREQ beneath it"
        console.print(f"{p.id}: {verdict_cell(p.verdict)} ({ids})", highlight=False, soft_wrap=True)
    lines = root_cause_lines(results)
    if lines:
        console.print("Root cause (budgets whose violations go with the requirement's):")
        for line in lines:
            console.print("  " + line, markup=False, highlight=False, soft_wrap=True)
    for line in crosscheck_lines(results):
        console.print(line, highlight=False, soft_wrap=True)
    for cx in results.counterexamples:
        value = "a step never occurred" if cx.value is None else f"{cx.value:.6g} {cx.unit}"
        command = replay_command(results.model.path, cx.run, results.seed, results.model.overrides)
        console.print(
            f"Counterexample: {cx.requirement} is violated worst in run {cx.run} ({value}); {command}",
            markup=False,
            highlight=False,
            soft_wrap=True,
        )
    if results.test_cases:
        console.print(_matrix(results))
        for c in results.test_cases:
            where = f" ({', '.join(c.paragraphs)})" if c.paragraphs else ""
            console.print(f"Test case {c.id}{where}: {verdict_cell(c.verdict)}", highlight=False, soft_wrap=True)
            for cx in c.counterexamples:
                value = "a step never occurred" if cx.value is None else f"{cx.value:.6g} {cx.unit}"
                command = replay_command(results.model.path, cx.run, results.seed, results.model.overrides, case=c.id)
                console.print(
                    f"  Counterexample: {cx.requirement} is violated worst in run {cx.run} of test case {c.id} "
                    f"({value}); {command}",
                    markup=False,
                    highlight=False,
                    soft_wrap=True,
                )
    if results.evidence is not None:
        for rid, reason in results.evidence.not_evaluable:
            console.print(f"{rid}: not evaluable from these traces: {reason}", markup=False, soft_wrap=True)
    failing = [r.id for r in results.requirements if r.verdict != "pass"]
    failing += [f"test case {c.id}" for c in results.test_cases if c.verdict != "pass"]
    tag = "PARTIAL, " if results.partial else ""
    if failing:
        console.print(f"[bold red]NOT COMPLIANT[/] ({tag}not passing: {', '.join(failing)})")
    else:
        console.print(f"[green]COMPLIANT[/] ({tag}every requirement passes)")


def register(app: typer.Typer) -> None:
    app.command("run")(run)
