"""``json``: the results themselves (``results.json``, format 1 of
``docs/results-format.md``), from which ``aebcheck report`` renders the dossier
again without simulating."""

from __future__ import annotations

from collections.abc import Mapping

from aebcheck.report.writers.base import Request, Writer


class Json(Writer):
    name = "json"
    files = ("results.json",)
    description = "results.json (the dossier renders again from it: aebcheck report)"

    def render(self, request: Request) -> Mapping[str, bytes]:
        return {"results.json": request.source.results.to_json().encode("utf-8")}


WRITER = Json()
