"""``aebcheck behaviors [NAME...] [--json]``: the installed behaviors.

Lists every registered behavior (built-ins, then plugins) with where it comes
from, its role for the analysis, its inputs, the value it publishes, its events
and its parameters (name, dimension and unit, default, accepted range,
description); ``NAME...`` restricts the list. ``--json`` prints one JSON list on
stdout instead (:func:`describe`). Plugins that could not be loaded are warned
about on stderr. Exit 0; 2 for an unknown name or clashing plugins.
"""

from __future__ import annotations

import json

import typer

from aebcheck.cli import EXIT_OK


def _si(x: float, dimension: str) -> float:
    """A normalised value in its SI unit (a time: ns -> s)."""
    return x / 1e9 if dimension == "time" else x


def describe(decl, origin) -> dict:
    """A behavior as plain JSON data; values in the parameter's SI unit (``unit``),
    ``default`` also as a model would write it."""
    from aebcheck.model.units import SI_UNIT, format_value

    params = []
    for p in decl.params:
        values = None if p.default is None else (p.default if p.many else (p.default,))
        rng = p.range
        params.append(
            {
                "name": p.name,
                "dimension": p.dimension,
                "unit": "s" if p.dimension == "time" else SI_UNIT.get(p.dimension, ""),
                "many": p.many,
                "required": p.default is None,
                "default": None if values is None else ", ".join(format_value(v, p.dimension) for v in values),
                "default_si": None
                if values is None
                else [_si(v, p.dimension) for v in values]
                if p.many
                else _si(values[0], p.dimension),
                "range": None if rng is None else rng.interval(lambda x, d=p.dimension: format_value(x, d)),
                "range_si": None
                if rng is None
                else {
                    "min": None if rng.min is None else _si(rng.min, p.dimension),
                    "max": None if rng.max is None else _si(rng.max, p.dimension),
                    "min_open": rng.min_open,
                    "max_open": rng.max_open,
                },
                "description": p.description,
            }
        )
    return {
        "name": decl.name,
        "description": decl.description,
        "origin": str(origin),
        "role": decl.role.role.value,
        "inputs": [{"reads": i.reads, "triggers": i.triggers, "description": i.description} for i in decl.inputs],
        "publishes": decl.publishes,
        "events": [{"name": e.name, "timing": e.timing.value, "description": e.description} for e in decl.events],
        "parameters": params,
    }


def _text(d: dict) -> list[str]:
    inputs = ", ".join(f"{i['reads']}" + ("" if i["triggers"] else " (does not trigger)") for i in d["inputs"])
    lines = [
        f"{d['name']}  [{d['role']}, {d['origin']}]",
        f"  {d['description']}",
        f"  inputs: {inputs or 'none'} -> publishes: {d['publishes']}",
        f"  events: {', '.join(e['name'] for e in d['events'])} (and activation, output)",
    ]
    if not d["parameters"]:
        return [*lines, "  parameters: none"]
    lines.append("  parameters:")
    for p in d["parameters"]:
        unit = f" [{p['unit']}]" if p["unit"] else ""
        kind = f"list of {p['dimension']}" if p["many"] else p["dimension"]
        default = "required" if p["required"] else f"default {p['default']}"
        within = f", in {p['range']}" if p["range"] else ""
        lines.append(f"    {p['name']}: {kind}{unit}, {default}{within}: {p['description']}")
    return lines


def behaviors(
    names: list[str] = typer.Argument(None, metavar="[NAME...]", help="Only these behaviors."),
    as_json: bool = typer.Option(False, "--json", help="Print the list as JSON on stdout."),
) -> None:
    """List the installed behaviors: parameters, inputs, events and role."""
    from aebcheck.model import registry

    reg = registry.current()  # clashing plugins: PluginError; an unknown NAME: UnknownBehavior (exit 2)
    chosen = [reg[n] for n in names] if names else list(reg.values())
    described = [describe(d, reg.origin(d.name)) for d in chosen]
    if as_json:
        typer.echo(json.dumps(described, indent=2))
    else:
        typer.echo("\n\n".join("\n".join(_text(d)) for d in described))
    raise typer.Exit(EXIT_OK)


def register(app: typer.Typer) -> None:
    app.command("behaviors")(behaviors)
