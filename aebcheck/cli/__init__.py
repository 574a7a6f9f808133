"""The ``aebcheck`` command line: thin wrappers that parse, call the layers and
map errors to exit codes (0 compliant, 1 not compliant or inconclusive, 2 bad
input or usage, 130 interrupted).

Each command lives in its own module with a ``register(app)`` function; the
modules are listed in :data:`COMMANDS`.
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import sys
import warnings
from typing import Callable, Iterator

import typer

from aebcheck import __version__

EXIT_OK, EXIT_FAIL, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130

#: command modules under ``aebcheck.cli``, registered in this order
COMMANDS: tuple[str, ...] = ("validate", "run", "sweep", "optimize", "analyze", "replay", "report", "behaviors")

app = typer.Typer(
    name="aebcheck",
    help="Event-chain timing analysis of driver-assistance functions, from regulation to dossier.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"aebcheck {__version__}")
        raise typer.Exit(EXIT_OK)


def _plugin_warnings() -> None:
    """Warnings about behavior plugins as one ``warning: ...`` line on stderr (not
    Python's ``file:line: Category`` form); other warnings as before."""
    shown = warnings.showwarning
    if getattr(shown, "aebcheck", False):
        return

    def show(message, category, filename, lineno, file=None, line=None):  # noqa: ANN001 - warnings' signature
        from aebcheck.model.registry import PluginWarning

        if issubclass(category, PluginWarning):
            sys.stderr.write(f"warning: {message}\n")
        else:
            shown(message, category, filename, lineno, file, line)

    show.aebcheck = True  # type: ignore[attr-defined]
    warnings.showwarning = show


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Print the version and exit."),
) -> None:
    """aebcheck: does the architecture meet the timing that regulations demand?"""
    _plugin_warnings()


@contextlib.contextmanager
def interrupted_exit(what: str) -> Iterator[None]:
    """A Ctrl-C within the block exits 130 with ``interrupted {what}; no file written``
    on stderr. For the steps before a command writes anything (loading the model, the
    analytic evaluation); the Monte Carlo loop reports its partial results itself."""
    try:
        yield
    except KeyboardInterrupt:
        sys.stderr.write(f"interrupted {what}; no file written\n")
        raise typer.Exit(EXIT_INTERRUPTED) from None


def _says_interrupted(command: Callable) -> Callable:
    """``command`` with any other Ctrl-C reported: typer would exit 130 without a word."""
    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except KeyboardInterrupt:
            sys.stderr.write("interrupted\n")
            raise typer.Exit(EXIT_INTERRUPTED) from None
    return wrapper


for _name in COMMANDS:
    importlib.import_module(f"aebcheck.cli.{_name}").register(app)
for _info in app.registered_commands:
    _info.callback = _says_interrupted(_info.callback)


def main() -> None:
    """Console-script entry point; usage errors exit 2 (click's convention), and so
    does a model that cannot be simulated (``SimulationError``, e.g. one that floods
    the engine's queue)."""
    try:
        app(standalone_mode=True)
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        sys.exit(EXIT_INTERRUPTED)
    except Exception as exc:
        from aebcheck.sim import SimulationError  # imported here: the CLI starts without numpy

        if not isinstance(exc, SimulationError):
            raise
        sys.stderr.write(f"error: {exc}\n")
        sys.exit(EXIT_BAD_INPUT)
