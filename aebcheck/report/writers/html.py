"""``html``: the dossier as one self-contained HTML page (``dossier.html``: figures
inline, no script, no network resource; print it to PDF for a submission)."""

from __future__ import annotations

from collections.abc import Mapping

from aebcheck.report.writers.base import Request, Writer


class Html(Writer):
    name = "html"
    files = ("dossier.html",)
    description = "dossier.html, self-contained (figures inline)"

    def render(self, request: Request) -> Mapping[str, bytes]:
        from aebcheck.report.render import render

        return {"dossier.html": render("html", request.context).encode("utf-8")}


WRITER = Html()
