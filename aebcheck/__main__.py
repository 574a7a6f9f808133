"""``python -m aebcheck`` is the same as the ``aebcheck`` console script.

The entry point imports the command line itself (the model layer with it, which
takes a moment), so that a Ctrl-C while it starts up exits 130 with a message
instead of a traceback, and a defect at import (a broken installation) is
reported like any other internal error: one line, the traceback in a file, exit 70."""

import sys


def main() -> None:
    try:
        from aebcheck.cli import main as cli_main
    except KeyboardInterrupt:
        sys.stderr.write("interrupted while starting up; no file written\n")
        sys.exit(130)  # aebcheck.errors.EXIT_INTERRUPTED; the command line could not be imported
    except Exception as exc:  # noqa: BLE001 - never a bare traceback, even before the command line exists
        from aebcheck.crash import internal_error
        from aebcheck.errors import EXIT_SOFTWARE

        sys.stderr.write(internal_error(exc) + "\n")
        sys.exit(EXIT_SOFTWARE)
    cli_main()


if __name__ == "__main__":
    main()
