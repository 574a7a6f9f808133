"""``md``: the dossier as GitHub-flavoured Markdown (``dossier.md``) with its
figures as SVG files beside it (``figures/*.svg``, named from ids:
:func:`aebcheck.report.ids.figure_file`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from aebcheck.report.writers.base import ReportError, Request, Writer


class Markdown(Writer):
    name = "md"
    files = ("dossier.md", "figures/*.svg")
    description = "dossier.md with its figures in figures/*.svg"

    def render(self, request: Request) -> Mapping[str, bytes]:
        from aebcheck.report.render import render

        out = {"dossier.md": render("md", request.context).encode("utf-8")}
        for fig in figures(request.context):
            if fig["file"] in out:
                raise ReportError(
                    f"two figures would be written to {fig['file']}: ids that differ only in case or punctuation"
                )
            out[fig["file"]] = fig["svg"].encode("utf-8")
        return out


def figures(ctx: Mapping[str, Any]) -> list[dict[str, str]]:
    """Every figure of the context, in dossier order."""
    figs = [*ctx["chain_figures"], ctx["swimlanes"]]
    if ctx["rates"]:
        figs.append(ctx["rates"])
    figs += [b["histogram"] for b in ctx["budgets"]["rows"] if b["histogram"]]
    for ev in ctx["evidence"]:
        cx = ev["counterexample"]
        figs += [f for f in (ev["histogram"], ev["root_cause_figure"], cx and cx["figure"]) if f]
    figs += [cx["figure"] for cx in ctx.get("case_counterexamples", [])]
    if ctx["resources"]:
        figs += ctx["resources"]["figures"]
    return figs


WRITER = Markdown()
