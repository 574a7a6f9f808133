"""Behaviors: what a function's job does, one module each.

A behavior module declares, in one :class:`Declaration`, the behavior's
parameters, inputs, published value, events, role for the analysis, semantic
checks and simulation class (:mod:`aebcheck.behaviors.declaration`); the class
implements the engine's interface (:mod:`aebcheck.behaviors.runtime`). The
built-ins live here; plugins are installed packages with an entry point in the
group ``aebcheck.behaviors`` (``docs/extending.md``). The registry of both is
:mod:`aebcheck.model.registry`.

This package imports only :mod:`aebcheck.physics` (and numpy), so that the model
layer can read the declarations and the simulation can run the classes
(``docs/architecture.md``). A plugin imports its vocabulary from here.
"""

from aebcheck.behaviors.declaration import (
    DIMENSIONS,
    GENERIC_EVENTS,
    NON_NEGATIVE,
    POSITIVE,
    PROBABILITY,
    UNIT_INTERVAL,
    VALUES,
    Actuation,
    Decides,
    Decision,
    Declaration,
    DeclarationError,
    DetectionProfile,
    Event,
    Forward,
    Input,
    Param,
    Params,
    Prediction,
    Range,
    RangeSource,
    Role,
    RoleInterface,
    Timing,
)
from aebcheck.behaviors.runtime import Behavior, Engine, Stream, Uniforms, World

__all__ = [
    "DIMENSIONS",
    "GENERIC_EVENTS",
    "NON_NEGATIVE",
    "POSITIVE",
    "PROBABILITY",
    "UNIT_INTERVAL",
    "VALUES",
    "Actuation",
    "Behavior",
    "Decides",
    "Decision",
    "Declaration",
    "DeclarationError",
    "DetectionProfile",
    "Engine",
    "Event",
    "Forward",
    "Input",
    "Param",
    "Params",
    "Prediction",
    "Range",
    "RangeSource",
    "Role",
    "RoleInterface",
    "Stream",
    "Timing",
    "Uniforms",
    "World",
]
