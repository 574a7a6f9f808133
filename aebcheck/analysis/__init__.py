"""Analysis: from simulated runs to verdicts a dossier can show.

* :mod:`~aebcheck.analysis.evaluate`: constraint values and violations per run;
* :mod:`~aebcheck.analysis.stats`: Clopper-Pearson intervals, runs needed (pure);
* :mod:`~aebcheck.analysis.summary`: order statistics and histograms;
* :mod:`~aebcheck.analysis.rootcause`: budgets that co-occur with violations;
* :mod:`~aebcheck.analysis.verdicts`: verdicts and the roll-up to paragraphs;
* :mod:`~aebcheck.analysis.results`: :class:`Results`, lossless to/from results.json;
* :mod:`~aebcheck.analysis.assemble`: :func:`judge` puts them together (the runs
  judged against the requirements: :class:`Results`).

Semantics in ``docs/statistics.md``; the JSON format in ``docs/results-format.md``.
"""

from aebcheck.analysis.assemble import CreatedError, created_timestamp, judge
from aebcheck.analysis.results import Results, ResultsError

__all__ = ["CreatedError", "Results", "ResultsError", "created_timestamp", "judge"]
