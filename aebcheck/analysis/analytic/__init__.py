"""Analytical evaluation beside the simulation (docs/analytic.md).

``evaluate_analytically(model)`` returns an :class:`AnalyticReport`: for every latency
constraint and budget the best/worst-case latency (exact over the phases, with
the Davare et al. 2007 and Duerr et al. 2019 bounds), its classification
against the constraint, the exact violation probability where the model allows
it, and the paper's design quantities. Modules: ``paths`` (steps -> functions),
``bounds`` (enumeration and bounds), ``derived`` (design quantities),
``quadrature`` and ``exact`` (probabilities), ``report`` (assembly).
"""

from aebcheck.analysis.analytic.report import AnalyticReport, ConstraintAnalysis, evaluate_analytically, not_computed

__all__ = ["AnalyticReport", "ConstraintAnalysis", "evaluate_analytically", "not_computed"]
