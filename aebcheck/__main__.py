"""``python -m aebcheck`` is the same as the ``aebcheck`` console script.

The entry point imports the command line itself (the model layer with it, which
takes a moment), so that a Ctrl-C while it starts up exits 130 with a message
instead of a traceback."""

import sys


def main() -> None:
    try:
        from aebcheck.cli import main as cli_main
    except KeyboardInterrupt:
        sys.stderr.write("interrupted while starting up; no file written\n")
        sys.exit(130)  # aebcheck.cli.EXIT_INTERRUPTED, which is what could not be imported
    cli_main()


if __name__ == "__main__":
    main()
