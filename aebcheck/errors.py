"""One base for every error aebcheck reports to its user: :class:`AebcheckError`.

An ``AebcheckError`` is an expected failure the user can act on (a bad model, a
bad argument, an unusable output directory, a clash of installed plugins) or an
interruption. It carries the exit code the command line ends with
(:attr:`AebcheckError.exit_code`) and the lines it prints on stderr
(:meth:`AebcheckError.lines`). The command line maps it in one place
(``aebcheck.cli.exit_for``); any other exception that reaches it is a defect,
reported as one ``internal error: ...`` line with a traceback file
(:mod:`aebcheck.crash`), exit :data:`EXIT_SOFTWARE`.

The module imports nothing of aebcheck, so that every layer (``behaviors``,
``model``, ``sim``, ``analysis``, ``levers``, ``report``) may derive from it. A
subclass keeps the builtin base its callers catch (``class UnitError(AebcheckError,
ValueError)``). Which classes are in the family, and which stay outside it, is
listed in ``docs/architecture.md`` (Errors).
"""

from __future__ import annotations

#: bad model, bad input or usage (click's convention for usage errors)
EXIT_BAD_INPUT = 2
#: an internal error, a defect of aebcheck or of a plugin (``EX_SOFTWARE`` of sysexits.h)
EXIT_SOFTWARE = 70
#: interrupted by Ctrl-C (128 + SIGINT, the shell's convention)
EXIT_INTERRUPTED = 130


class AebcheckError(Exception):
    """An error for the user: the message says what is wrong and, where it can, how to
    fix it. The command line prints :meth:`lines` on stderr and exits :attr:`exit_code`."""

    exit_code: int = EXIT_BAD_INPUT

    def lines(self) -> list[str]:
        """The lines shown on stderr: ``error: `` and each line of the message."""
        text = str(self)
        return [f"error: {line}" for line in text.splitlines()] or [f"error: {type(self).__name__}"]


class UsageError(AebcheckError):
    """Command-line arguments that cannot be used (together); the message names them.
    (An argument that does not parse at all is typer's usage error, also exit 2.)"""


class FileError(AebcheckError):
    """A file or directory named by the user that cannot be read or written; the
    message names it and says why (the operating system's reason)."""


class Interruption(AebcheckError):
    """Ctrl-C, caught where the work could stop cleanly (the Monte Carlo loop, a
    sweep): exit 130. Commands that can show partial results catch it; one that
    reaches the command line prints its message as it is (no ``error:``)."""

    exit_code = EXIT_INTERRUPTED

    def lines(self) -> list[str]:
        return str(self).splitlines() or ["interrupted"]
