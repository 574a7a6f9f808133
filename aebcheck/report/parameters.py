"""Every parameter of a model, found by walking its composed document (the values
as written; the typed model says which behavior a function has).

A parameter is a leaf that is a quantity (``"10 ms"``, ``"30 m/s"``) or a
number (rates, confidences, counts). Free text (titles, descriptions), ids and
enumerations (``view``, ``kind``, ``behavior``) are not parameters. Each is
reported with its JSON pointer into the composed model (after ``extends`` and
``--set``), where it was written (``file:line`` of the model or of the file it
extends, or the ``--set`` assignment), its unit and its SI value.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from aebcheck.model import registry
from aebcheck.model.types import Model
from aebcheck.model.units import SI_UNIT, UNITS, UnitError, format_value, parse_quantity

_DIMENSIONS = tuple(UNITS)
#: keys whose values are never parameters, even when they look numeric
_NOT_PARAMETERS = {"aebcheck", "title", "text", "description", "series", "name", "extends"}
#: top-level sections in the order a reader expects them, with a heading each
SECTIONS = {
    "scenario": "Scenario",
    "vehicle": "Vehicle",
    "functions": "Functions",
    "links": "Links",
    "requirements": "Requirements and acceptance",
    "simulation": "Simulation",
}


@dataclass(frozen=True)
class Parameter:
    """One parameter: ``pointer`` into the composed document, the value as
    written, its dimension and unit ("" for plain numbers) and SI value."""

    pointer: str
    section: str
    owner: str  # the element it belongs to, e.g. "data_acquisition"
    name: str  # the path below the owner, e.g. "params/r_g"
    written: str
    dimension: str
    si_value: float
    si_unit: str
    origin: str = "model"  # "model" (written in the document) or "default of <behavior>"
    description: str = ""  # from the behavior library, for function params
    written_at: str = ""  # "file:line" or "--set path=value"; "" if unknown (older results)


def _escape(part: object) -> str:
    return str(part).replace("~", "~0").replace("/", "~1")


def _leaves(node: Any, path: tuple[str, ...]) -> Iterator[tuple[tuple[str, ...], Any]]:
    if isinstance(node, Mapping):
        for key, value in node.items():
            if str(key) in _NOT_PARAMETERS:
                continue
            yield from _leaves(value, (*path, str(key)))
    elif isinstance(node, (list, tuple)):  # the model's document is frozen: its lists are tuples
        for i, value in enumerate(node):
            yield from _leaves(value, (*path, str(i)))
    else:
        yield path, node


def _classify(value: Any) -> tuple[str, float, str] | None:
    """``(dimension, si value, si unit)`` of a parameter value, or None if it is not one."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return "number", float(value), ""
    if isinstance(value, str):
        try:
            q = parse_quantity(value, _DIMENSIONS)
        except UnitError:
            return None
        return q.dimension, q.si, SI_UNIT[q.dimension]
    return None


def parameters(model: Model) -> list[Parameter]:
    """All parameters of ``model``'s document, grouped by :data:`SECTIONS` order, then
    document order, each with where it was written (``model.origins``)."""
    doc, origins = model.document, model.origins
    found = []
    order = list(SECTIONS) + [k for k in doc if k not in SECTIONS]
    for section in order:
        if section not in doc or section in ("regulations", "chains", "components") or section in _NOT_PARAMETERS:
            continue
        for path, value in _leaves(doc[section], (section,)):
            kind = _classify(value)
            if kind is None:
                continue
            has_owner = section in ("functions", "links", "requirements") and len(path) > 2
            owner = path[1] if has_owner else ""
            name = "/".join(path[2:] if has_owner else path[1:])
            ptr = "/" + "/".join(_escape(p) for p in path)
            found.append(
                Parameter(
                    ptr,
                    section,
                    owner,
                    name,
                    str(value),
                    kind[0],
                    kind[1],
                    kind[2],
                    description=_describe(model, path),
                    written_at=origins.get(ptr, ""),
                )
            )
        if section == "functions":
            found.extend(_defaults(model))
    return found


def _describe(model: Model, path: tuple[str, ...]) -> str:
    """The behavior's description of a function parameter (``params/<name>`` or an
    element ``params/<name>/<i>`` of a list)."""
    if len(path) in (4, 5) and path[0] == "functions" and path[2] == "params":
        param = registry.current()[model.function(path[1]).behavior].param(path[3])
        if param is not None and (len(path) == 4 or param.many):
            return param.description
    return ""


def _defaults(model: Model) -> list[Parameter]:
    """Behavior parameters that the model leaves at the behavior's default (a list
    default: one parameter per element, as written ones)."""
    functions: Mapping[str, Mapping[str, Any]] = model.document["functions"]
    out = []
    for fn in model.functions:
        behavior = registry.current()[fn.behavior]
        written = functions[fn.id].get("params", {})
        for param in behavior.params:
            if param.name in written or param.default is None:
                continue
            values = param.default if param.many and isinstance(param.default, tuple) else (param.default,)
            for i, value in enumerate(values):
                suffix = f"/{i}" if param.many else ""
                assert isinstance(value, (int, float))
                si_value = value / 1e9 if param.dimension == "time" else float(value)
                unit = "s" if param.dimension == "time" else SI_UNIT.get(param.dimension, "")
                out.append(
                    Parameter(
                        f"/functions/{_escape(fn.id)}/params/{_escape(param.name)}{suffix}",
                        "functions",
                        fn.id,
                        f"params/{param.name}{suffix}",
                        format_value(value, param.dimension),
                        param.dimension,
                        si_value,
                        unit,
                        origin=f"default of {behavior.name}",
                        description=param.description,
                    )
                )
    return out


def grouped(model: Model) -> list[dict[str, Any]]:
    """Parameters per section for the template: ``[{"id", "title", "parameters"}]``."""
    groups: dict[str, list[Parameter]] = {}
    for p in parameters(model):
        groups.setdefault(p.section, []).append(p)
    return [{"id": s, "title": SECTIONS.get(s, s.capitalize()), "parameters": ps} for s, ps in groups.items()]
