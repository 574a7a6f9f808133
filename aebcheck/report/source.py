"""What a dossier is rendered from: the typed :class:`~aebcheck.analysis.results.Results`
and the :class:`~aebcheck.model.types.Model` built once from the snapshot they carry.

The results hold the statistics and verdicts; the model snapshot
(``results.model.document``, the composed model after ``extends`` and ``--set``)
holds the structure the dossier draws: requirements, chains, functions,
components. :meth:`Source.of` builds that snapshot into a typed model at the
boundary (:func:`aebcheck.model.model_from_document`), so every renderer reads
typed fields; only the values as written (a period as ``"10 Hz"``, a parameter
table's text) come from the document itself. A snapshot that does not build is
a :class:`~aebcheck.analysis.results.ResultsError` naming the pointer of each
problem below ``/model/document`` (results read from JSON had their snapshot
checked against the schema too: :mod:`aebcheck.analysis.resultscheck`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from aebcheck.analysis.results import Results
from aebcheck.analysis.resultscheck import ResultsError
from aebcheck.model import ModelError, model_from_document
from aebcheck.model.types import Model


@dataclass(frozen=True, kw_only=True)
class Source:
    """The results of one analysis and the model they were made from."""

    results: Results
    model: Model

    @classmethod
    def of(cls, results: Source | Results | Mapping[str, Any]) -> Source:
        """The source of ``results`` (a Results, or its ``to_dict()`` data:
        :func:`typed_results`); ResultsError when the snapshot is not a model."""
        if isinstance(results, Source):
            return results
        typed = typed_results(results)
        try:
            model = model_from_document(typed.model.document, source=typed.model.path, origins=typed.model.origins)
        except ModelError as exc:  # as the results check words the snapshot's problems
            raise ResultsError(
                problems=[("/model/document" + p.pointer, f"the model snapshot: {p.message}") for p in exc.problems]
            ) from None
        return cls(results=typed, model=model)


def typed_results(results: Results | Mapping[str, Any]) -> Results:
    """``results`` as :class:`Results`: data (``Results.to_dict()``) read into its
    dataclasses as they are; judging a results.json is its reader's
    (:meth:`Results.from_json`), so a renderer given data shows what it holds."""
    return results if isinstance(results, Results) else Results.from_dict(results, validate=False)
