"""Writing the dossier: every output rendered in memory first, then the whole
set written as one directory (:func:`aebcheck.outdir.replace_directory`: a
temporary sibling directory swapped in, the output directory locked against a
concurrent run), so that a reader never sees a partial or mixed dossier and a
failed render or a Ctrl-C before the swap leaves the previous one untouched.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any, Callable, Iterable

from aebcheck.model.names import slug_collisions
from aebcheck.outdir import OutDirError, check_target, replace_directory
from aebcheck.report.context import build_context
from aebcheck.report.junit import junit_xml
from aebcheck.report.render import render

FORMATS: tuple[str, ...] = ("html", "md", "json", "junit")
FILES = {"html": "dossier.html", "md": "dossier.md", "json": "results.json", "junit": "junit.xml"}


class ReportError(ValueError):
    """Bad report request (unknown format, unusable output directory)."""


def parse_formats(text: str) -> tuple[str, ...]:
    """``"html,md"`` -> ``("html", "md")``, in :data:`FORMATS` order; raises ReportError."""
    wanted = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = sorted(set(wanted) - set(FORMATS))
    if unknown or not wanted:
        raise ReportError(f"unknown format(s) {', '.join(unknown) or '(none)'}; choose from {','.join(FORMATS)}")
    return tuple(f for f in FORMATS if f in wanted)


def owned_by(names: Iterable[str]) -> Callable[[str], bool]:
    """Whether a relative path (``/``-terminated for a directory) is something a
    dossier of the files ``names`` holds, so that its directory may be replaced
    whole: those files, ``figures/*.svg``, and the ``.*.tmp`` files that a killed
    per-file write of earlier versions left."""
    pattern = re.compile("|".join(map(re.escape, names)) + r"|figures/|figures/[^/]+\.svg|(figures/)?\.[^/]+\.tmp")
    return lambda rel: pattern.fullmatch(rel) is not None


owned = owned_by(FILES.values())


def _docs_base(out_dir: Path) -> str:
    """Relative link from ``out_dir`` (relative to the working directory) to the
    project's docs/ (``docs/`` if not found)."""
    docs = Path(__file__).resolve().parents[2] / "docs"
    if docs.is_dir():
        return Path(os.path.relpath(docs, out_dir.resolve())).as_posix() + "/"
    return "docs/"


def render_dossier(results: Any, out_dir: Path, formats: Iterable[str] = FORMATS,
                   shown_out: str | None = None) -> dict[str, bytes]:
    """All outputs as ``{relative path: bytes}``, nothing written. ``results`` is a
    :class:`~aebcheck.analysis.results.Results` (or its ``to_dict()`` data).

    ``shown_out`` is the output directory as the Reproduce commands name it (as
    typed on the command line; default ``out_dir``); the link to the docs is
    relative to it, so the bytes do not depend on where they are written."""
    data = results.to_dict() if hasattr(results, "to_dict") else results
    collisions = slug_collisions(data["model"].get("document") or {})
    if collisions:
        raise ReportError(f"cannot name the dossier's figures and anchors: {collisions[0][1]} (at {collisions[0][0]})")
    formats = tuple(formats)
    shown = str(out_dir) if shown_out is None else str(shown_out)
    out: dict[str, bytes] = {}
    if "html" in formats or "md" in formats:
        shown_formats = None if set(formats) == set(FORMATS) else formats
        ctx = build_context(data, docs_base=_docs_base(Path(shown)), out_dir=shown, formats=shown_formats)
        for fmt in ("html", "md"):
            if fmt in formats:
                out[FILES[fmt]] = render(fmt, ctx).encode("utf-8")
        if "md" in formats:
            for fig in _figures(ctx):
                if fig["file"] in out:
                    raise ReportError(f"two figures would be written to {fig['file']}: ids that differ only in "
                                      "case or punctuation")
                out[fig["file"]] = fig["svg"].encode("utf-8")
    if "json" in formats:
        text = results.to_json() if hasattr(results, "to_json") else None
        if text is None:
            import json
            text = json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
        out[FILES["json"]] = text.encode("utf-8")
    if "junit" in formats:
        out[FILES["junit"]] = junit_xml(data)
    return out


def _figures(ctx: dict[str, Any]) -> list[dict[str, str]]:
    figs = list(ctx["chain_figures"]) + [ctx["swimlanes"]]
    if ctx["rates"]:
        figs.append(ctx["rates"])
    figs += [b["histogram"] for b in ctx["budgets"]["rows"] if b["histogram"]]
    for ev in ctx["evidence"]:
        cx = ev["counterexample"]
        figs += [f for f in (ev["histogram"], ev["root_cause_figure"], cx and cx["figure"]) if f]
    return figs


def write_dossier(results: Any, out_dir: str | os.PathLike[str], formats: Iterable[str] = FORMATS,
                  shown_out: str | None = None) -> list[Path]:
    """Render the chosen outputs and write them as the directory ``out_dir``, which
    then holds exactly these files (a previous dossier there is replaced whole);
    returns the paths written. ReportError for an unusable directory (not a
    dossier, in use by another process); ``shown_out``: see :func:`render_dossier`."""
    out = Path(out_dir)
    try:
        check_target(out, owned)  # before rendering: a directory that cannot take it fails fast
        files = render_dossier(results, out, formats, shown_out)
        replace_directory(out, files, owned)
    except OutDirError as exc:
        raise ReportError(str(exc)) from None
    return [out / rel for rel in files]
