"""What the command line does with a defect (an exception that is not an
:class:`~aebcheck.errors.AebcheckError`): one line on stderr and the traceback in
a file, never a bare traceback on the terminal.

:func:`internal_error` writes the report into :func:`crash_dir`
(``$XDG_CACHE_HOME/aebcheck``, else ``~/.cache/aebcheck``; the system's temporary
directory if that cannot be used), as ``crash-<UTC time>-<pid>-<random>.txt``
created by :func:`tempfile.mkstemp` (a new file, readable by its owner only, never
an existing path or link), and returns the line to print::

    internal error: RuntimeError: boom; details in /home/u/.cache/aebcheck/crash-20250101T120000Z-4242-x1y2.txt

The report is never written into the dossier or any directory a command writes.
Standard library only: ``aebcheck.__main__`` uses it when the command line
itself cannot be imported.
"""

from __future__ import annotations

import os
import platform
import sys
import tempfile
import time
import traceback
from collections.abc import Mapping
from pathlib import Path

#: the longest message shown on the line (the whole message is in the report)
MAX_SHOWN = 300


def crash_dir(environ: Mapping[str, str] = os.environ) -> Path:
    """``$XDG_CACHE_HOME/aebcheck`` (an absolute XDG_CACHE_HOME only, as the XDG
    specification demands), else ``~/.cache/aebcheck``."""
    base = environ.get("XDG_CACHE_HOME", "")
    if not os.path.isabs(base):
        base = os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "aebcheck"


def one_line(text: str, limit: int = MAX_SHOWN) -> str:
    """``text`` on one line: whitespace runs (line breaks too) as one space, other
    unprintable characters escaped, at most ``limit`` characters."""
    flat = " ".join(text.split())
    flat = "".join(
        c if c.isprintable() else c.encode("unicode_escape", "backslashreplace").decode("ascii") for c in flat
    )
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def report_text(exc: BaseException, argv: list[str] | None = None) -> str:
    """The report: what ran (version, Python, platform, command line) and the traceback
    with its chained causes (a worker process's traceback included)."""
    from aebcheck import __version__

    head = [
        f"aebcheck {__version__} internal error",
        f"python {sys.version.split()[0]} on {platform.platform()}",
        "command: " + " ".join(sys.argv if argv is None else argv),
        "",
    ]
    return "\n".join(head) + "".join(traceback.format_exception(exc))


def write_report(exc: BaseException, directories: list[Path] | None = None) -> Path:
    """The report of ``exc`` as a new file in the first of ``directories`` (default:
    :func:`crash_dir`, then the temporary directory) that can take it; the last
    directory's OSError if none can."""
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    text = report_text(exc)
    error: OSError | None = None
    for directory in directories or [crash_dir(), Path(tempfile.gettempdir())]:
        try:
            directory.mkdir(mode=0o700, parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(prefix=f"crash-{stamp}-{os.getpid()}-", suffix=".txt", dir=directory)
            with os.fdopen(fd, "w", encoding="utf-8", errors="backslashreplace") as fh:
                fh.write(text)
            return Path(name)
        except OSError as exc_dir:
            error = exc_dir
    assert error is not None
    raise error


def internal_error(exc: BaseException, directories: list[Path] | None = None) -> str:
    """Write the report of ``exc`` (:func:`write_report`) and return the one line that
    says so: ``internal error: <type>: <message>; details in <file>``, or that the
    report could not be written and why."""
    message = one_line(str(exc))
    head = f"internal error: {type(exc).__name__}" + (f": {message}" if message else "")
    try:
        path = write_report(exc, directories)
    except Exception as why:  # noqa: BLE001 - whatever keeps the report from being written, the line says it
        return f"{head}; the traceback could not be written ({one_line(str(why))}); please report"
    return f"{head}; details in {path}"
