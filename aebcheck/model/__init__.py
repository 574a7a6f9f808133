"""The model layer: YAML in, a frozen, checked :class:`~aebcheck.model.types.Model` out.

``load_model(path, overrides)`` reads the file safely (bounded size, depth and
alias expansion), composes ``extends``, applies ``--set`` overrides, validates
against the JSON Schema, normalises units and runs the semantic checks. Any
error raises :class:`ModelError` carrying :class:`Problem` objects with the
file, line and column of the offending node. Format: ``docs/model-format.md``.
"""

from aebcheck.model.loader import canonical_sha256, check_model, load_model, model_from_document
from aebcheck.model.problems import ModelError, Problem
from aebcheck.model.types import Model

__all__ = ["Model", "ModelError", "Problem", "canonical_sha256", "check_model", "load_model", "model_from_document"]
