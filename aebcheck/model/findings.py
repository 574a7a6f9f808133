"""The problems the semantic checks find, each placed at the line and column of
its JSON pointer (:mod:`aebcheck.model.semantics` and
:mod:`aebcheck.model.semantics_arch` both report into one :class:`Report`)."""

from __future__ import annotations

from aebcheck.model.problems import Problem, Severity
from aebcheck.model.yamlsafe import Tree


class Report:
    """Collects problems, placing each at the mark of its pointer."""

    def __init__(self, tree: Tree):
        self.tree = tree
        self.problems: list[Problem] = []

    def error(self, ptr: str, message: str, key: bool = False, severity: Severity = "error") -> None:
        """A problem at ``ptr`` (``key``: at the mapping key rather than its value)."""
        self.problems.append(Problem.at(self.tree.mark(ptr, key), ptr, message, severity))


__all__ = ["Report"]
