"""``aebcheck report RESULTS.json --out DIR [--format html,md,json,junit]``.

Renders the dossier again from a results file, without simulating (the
results carry the model snapshot). Prints the paths written on stdout.
Exit 0 when written, 2 for an unreadable or malformed results file, an
unknown format or an unusable output directory.
"""

from __future__ import annotations

from pathlib import Path

import typer

from aebcheck.cli import EXIT_BAD_INPUT, EXIT_OK

FORMAT_HELP = "Comma-separated outputs: html, md, json, junit (default: all)."


def report(
    results: Path = typer.Argument(..., metavar="RESULTS.json", help="A results.json written by 'aebcheck run'."),
    out: Path = typer.Option(..., "--out", metavar="DIR", help="Directory of the dossier (replaced whole: new, empty or a previous dossier)."),
    formats: str = typer.Option("html,md,json,junit", "--format", metavar="LIST", help=FORMAT_HELP),
) -> None:
    """Render the homologation dossier from results.json (no simulation)."""
    from aebcheck.analysis.results import Results, ResultsError
    from aebcheck.analysis.resultsfile import read_results_json
    from aebcheck.cli.common import dossier_dir_or_exit, stderr_console, write_dossier_or_exit
    from aebcheck.report import ReportError, parse_formats

    dossier_dir_or_exit(str(out), stderr_console())
    try:
        chosen = parse_formats(formats)
        data = Results.from_dict(read_results_json(results))  # bounded: size, nesting, values
    except ReportError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except ResultsError as exc:  # one line per problem: "error: FILE: /json/pointer: message"
        for line in str(exc).splitlines():
            typer.echo(f"error: {results}: {line}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    written = write_dossier_or_exit(data, str(out), chosen, stderr_console())
    for path in written:
        typer.echo(str(path))
    raise typer.Exit(EXIT_OK)


def register(app: typer.Typer) -> None:
    app.command("report")(report)
