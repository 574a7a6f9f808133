"""Helpers every command shares: consoles, the progress decision, ``--set``
parsing, the ``created`` timestamp check, loading a model (or preparing a
search) or exiting 2, writing an output to a file or stdout, the executor of
sweeps and searches, rate formatting and the verdict colours."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Callable, NoReturn, TypeVar

import typer
from rich.console import Console

from aebcheck.cli import EXIT_BAD_INPUT, EXIT_INTERRUPTED, interrupted_exit
from aebcheck.files import write_file

if TYPE_CHECKING:
    import concurrent.futures as cf

    from aebcheck.analysis.results import Results
    from aebcheck.model import ModelError
    from aebcheck.model.types import Model

T = TypeVar("T")


def console(stderr: bool = False) -> Console:
    """A console on stdout or stderr; wide enough for the verdict table when
    the stream is not a terminal (rich would assume 80 columns)."""
    c = Console(stderr=stderr, highlight=False)
    if not c.is_terminal and "COLUMNS" not in os.environ:
        c = Console(stderr=stderr, highlight=False, width=160)
    return c


def stderr_console() -> Console:
    """Messages on stderr, one per line and never wrapped, so that tools can parse
    ``path:line:col: error: ...``."""
    c = console(stderr=True)
    c.soft_wrap = True
    return c


def show_progress(quiet: bool, environ=os.environ, stream=sys.stderr) -> bool:
    """A progress bar only for a person watching: not with ``--quiet``, not when
    stderr is not a terminal, not with ``NO_COLOR`` set or ``TERM=dumb``."""
    if quiet or "NO_COLOR" in environ or environ.get("TERM") == "dumb":
        return False
    return bool(getattr(stream, "isatty", lambda: False)())


def parse_sets(items: list[str]) -> dict[str, str]:
    """``["a.b=1 ms", ...]`` -> ``{"a.b": "1 ms"}``; a malformed item is a usage error (exit 2)."""
    out: dict[str, str] = {}
    for item in items:
        path, sep, value = item.partition("=")
        if not sep or not path.strip():
            raise typer.BadParameter(f"{item!r} is not PATH=VALUE (e.g. simulation.runs=1000)", param_hint="--set")
        out[path.strip()] = value.strip()
    return out


def created_or_exit(err: Console) -> str:
    """The ``created`` timestamp; a malformed SOURCE_DATE_EPOCH is a usage error
    (exit 2), found before any simulation."""
    from aebcheck.analysis import CreatedError, created_timestamp

    try:
        return created_timestamp()
    except CreatedError as exc:
        err.print(f"error: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def _problems_exit(exc: "ModelError", err: Console) -> NoReturn:
    for problem in exc.problems:
        err.print(str(problem), markup=False, highlight=False)
    raise typer.Exit(EXIT_BAD_INPUT)


def load_or_exit(path: Path, overrides: dict[str, str], err: Console) -> "Model":
    """The loaded model, or the problems on stderr and exit 2 (exit 130 on Ctrl-C)."""
    from aebcheck.model import ModelError, load_model

    with interrupted_exit("while loading the model"):
        try:
            return load_model(path, overrides=overrides)
        except ModelError as exc:
            _problems_exit(exc, err)


def prepare_or_exit(prepare: Callable[[], T], err: Console) -> T:
    """``prepare()``; a bad lever or model value is printed and exits 2."""
    from aebcheck.levers.grid import LeverError
    from aebcheck.model import ModelError

    try:
        return prepare()
    except LeverError as exc:
        err.print(f"error: {exc}", markup=False)
    except ModelError as exc:
        _problems_exit(exc, err)
    raise typer.Exit(EXIT_BAD_INPUT)


def write_output(target: str, text: str, err: Console) -> None:
    """``text`` to stdout (``target`` ``-``) or into the file ``target``
    (:func:`aebcheck.files.write_file`: atomically, or streamed into a FIFO or
    device); a file that cannot be written exits 2."""
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    try:
        write_file(Path(target), text)
    except OSError as exc:
        err.print(f"error: cannot write {target}: {exc.strerror or exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def dossier_dir_or_exit(out: str, err: Console, owned: Callable[[str], bool] | None = None) -> None:
    """Exit 2 unless ``out`` can take a dossier (checked before any work): a
    directory of its own (not ``""``, ``.``, ``..``), new or holding only what
    ``owned`` accepts (default: the files of the main dossier)."""
    from aebcheck.outdir import OutDirError, check_target
    from aebcheck.report.write import owned as dossier_files

    try:
        check_target(out, owned or dossier_files)
    except OutDirError as exc:
        err.print(f"error: --out: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


def write_dossier_or_exit(results: "Results", out: str, formats: "tuple[str, ...] | None", err: Console) -> list:
    """The dossier as the directory ``out`` (every file rendered first, the whole
    directory swapped in at once); its Reproduce section names ``out`` as typed.
    Returns the paths written; an unusable or busy directory exits 2."""
    from aebcheck.outdir import InterruptedAfterSwap
    from aebcheck.report import FORMATS, ReportError, write_dossier

    try:
        return write_dossier(results, out, formats or FORMATS, shown_out=out)
    except KeyboardInterrupt as exc:
        done = (f"the new dossier in {out} is complete (Ctrl-C came as it was swapped in)"
                if isinstance(exc, InterruptedAfterSwap) else f"no file written, {out} is as it was")
        err.print(f"interrupted while writing the dossier: {done}", markup=False)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    except ReportError as exc:
        err.print(f"error: {exc}", markup=False)
    except OSError as exc:
        err.print(f"error: cannot write the dossier into {out}: {exc.strerror or exc}", markup=False)
    raise typer.Exit(EXIT_BAD_INPUT)


def capped_jobs(jobs: int | None, err: Console, remote: bool = False) -> int | None:
    """``--jobs``, at most :func:`aebcheck.limits.max_jobs` local workers: more is capped
    with a warning, since the results are the same for any number. ``remote``: the
    workers are a Dask scheduler's, ``--jobs`` only sizes the chunks (not capped)."""
    from aebcheck.limits import JOBS_PER_CORE, available_cores, max_jobs

    if jobs is None or remote or jobs <= max_jobs():
        return jobs
    err.print(f"warning: --jobs {jobs} is more than {JOBS_PER_CORE} x the {available_cores()} available cores; "
              f"using {max_jobs()} workers (the results are the same for any number)", markup=False)
    return max_jobs()


def open_executor(kind: str, jobs: int | None, scheduler: str | None, err: Console) -> "cf.Executor":
    """The executor of ``--executor``/``--scheduler``, or the error on stderr and exit 2."""
    from aebcheck.levers.executors import ExecutorError, make_executor

    try:
        return make_executor(kind, jobs=jobs, scheduler=scheduler)
    except ExecutorError as exc:
        err.print(f"error: {exc}", markup=False)
        raise typer.Exit(EXIT_BAD_INPUT) from None


STYLE = {"pass": "green", "fail": "bold red", "inconclusive": "yellow",
          "complies": "green", "does-not-comply": "bold red", "not-demonstrated": "yellow"}


def fmt_rate(p: float) -> str:
    """A rate in percent with enough digits to tell small rates apart."""
    if p == 0.0:
        return "0 %"
    if p == 1.0:
        return "100 %"
    pct = 100.0 * p
    return f"{pct:.2f} %" if pct >= 0.1 else f"{pct:.2g} %"


def verdict_cell(verdict: str) -> str:
    """A verdict (or compliance) in its colour, as rich markup."""
    return f"[{STYLE[verdict]}]{verdict}[/]"
