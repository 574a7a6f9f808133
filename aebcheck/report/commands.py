"""Command lines that the dossier and the terminal print for a reader to run:
the ones that regenerate results and dossier (Reproduce), and the one that
replays a run (the counterexample)."""

from __future__ import annotations

import calendar
import shlex
import time
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

from aebcheck.analysis.methods import DEFAULT_METHOD

if TYPE_CHECKING:
    from aebcheck.analysis.results import Results


def _set_args(overrides: Mapping[str, str]) -> list[str]:
    """The ``--set`` assignments, in their order."""
    return [arg for path, value in overrides.items() for arg in ("--set", f"{path}={value}")]


def source_date_epoch(created: str) -> int | None:
    """``"2025-10-01T00:00:00Z" -> 1759276800``: the SOURCE_DATE_EPOCH that pins
    ``created``; None for a date not in that form."""
    try:
        return calendar.timegm(time.strptime(created, "%Y-%m-%dT%H:%M:%SZ"))
    except (TypeError, ValueError):
        return None


def reproduce(results: Results, out_dir: str = "DIR", formats: Iterable[str] | None = None) -> dict[str, Any]:
    """The command lines that regenerate the results and this dossier, byte for byte:
    the model path as given, runs, seed, every ``--set`` in order, the output
    directory and (when not the default) the formats, with SOURCE_DATE_EPOCH pinning
    the date. ``--jobs`` is left out: it changes the speed, never the numbers."""
    overrides = results.model.overrides
    run = [
        "aebcheck",
        "run",
        results.model.path or "MODEL.yaml",
        "--runs",
        str(results.runs),
        "--seed",
        str(results.seed),
        *_set_args(overrides),
        *(["--method", results.method] if results.method != DEFAULT_METHOD else []),
        *(["--rare"] if results.rare else []),
        "--out",
        out_dir,
    ]
    evidence = results.evidence
    if evidence is not None:  # aebcheck check: the same model judged on the same recordings
        mapping = ["--mapping", evidence.mapping] if evidence.mapping else []
        traces = [t.path for t in evidence.traces]
        run = ["aebcheck", "check", results.model.path or "MODEL.yaml", *traces, *mapping, *_set_args(overrides)]
        run += ["--out", out_dir]
    if formats is not None:
        run += ["--format", ",".join(formats)]
    epoch = source_date_epoch(results.created)
    env = f"SOURCE_DATE_EPOCH={epoch} " if epoch is not None else ""
    results_json = out_dir.rstrip("/") + "/results.json"
    return {
        "run": env + shlex.join(run),
        "epoch": epoch,
        "created": results.created,
        "overrides": list(overrides.items()),
        "report": env + shlex.join(["aebcheck", "report", results_json, "--out", out_dir]),
    }


def replay_command(model_path: str, run: int, seed: int, overrides: Mapping[str, str], btf: str | None = None) -> str:
    """The shell command that replays run ``run`` of ``seed`` (``aebcheck replay``),
    with the ``--set`` assignments the results were made with, in their order."""
    command = [
        "aebcheck",
        "replay",
        model_path or "MODEL.yaml",
        "--run",
        str(run),
        "--seed",
        str(seed),
        *_set_args(overrides),
    ]
    return shlex.join(command + (["--btf", btf] if btf else []))
