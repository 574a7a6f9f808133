"""The behaviors as the model layer sees them: the registry's declarations by name
(:data:`BEHAVIORS`), the events every function emits and the scenario's events.

Each behavior declares itself in one module (:mod:`aebcheck.behaviors`); the
registry (:mod:`aebcheck.model.registry`) holds the built-ins and the installed
plugins. Semantics and equations: ``docs/semantics.md``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from aebcheck.behaviors.declaration import GENERIC_EVENTS, VALUES, Declaration, Param
from aebcheck.model import registry

#: Events of the scenario (``observes: {scenario: ...}``): ``object_in_range`` is the
#: instant the object is at the largest maximum range of the model's range sources.
SCENARIO_EVENTS: tuple[str, ...] = ("object_in_range",)


class _Registered(Mapping[str, Declaration]):
    """The registry in use (:func:`registry.current`), read at each access."""

    def __getitem__(self, name: str) -> Declaration:
        return registry.current()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(registry.current())

    def __len__(self) -> int:
        return len(registry.current())


#: behavior name -> its :class:`Declaration` (``.params``, ``.inputs``, ``.events``, ...)
BEHAVIORS: Mapping[str, Declaration] = _Registered()

__all__ = ["BEHAVIORS", "GENERIC_EVENTS", "SCENARIO_EVENTS", "VALUES", "Declaration", "Param"]
