"""The model's JSON Schema (draft-07), generated from code so that it cannot drift
from the behavior library.

``schemas/model.schema.json`` and its packaged copy ``aebcheck/data/model.schema.json``
are this module's output (``python -m aebcheck.model.schemadef`` rewrites both; a
test asserts they are current). Two extension keywords, ignored by editors, let
the loader check quantities with the unit parser: ``x-dimension`` (a units
dimension, or ``period`` for a time or frequency) and ``x-positive``.
``x-literals`` lists words allowed instead of a quantity (``random``);
``x-message`` replaces a generic message for a union.
"""

from __future__ import annotations

import json
from pathlib import Path

from aebcheck.limits import MAX_RUNS
from aebcheck.model.behaviors import BEHAVIORS, SCENARIO_EVENTS
from aebcheck.model.types import LEVELS, QUANTITIES, QUANTITY_DIMENSIONS
from aebcheck.model.units import SI_UNIT

SCHEMA_ID = "urn:aebcheck:schema:model:1"
ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_. -]*$"


def obj(desc: str, props: dict, required: tuple[str, ...] = (), **extra) -> dict:
    out = {"type": "object", "description": desc, "properties": props, "additionalProperties": False}
    if required:
        out["required"] = list(required)
    out.update(extra)
    return out


def idmap(desc: str, item: dict) -> dict:
    """A mapping keyed by id (the key is the element's id)."""
    return {"type": "object", "description": desc, "propertyNames": {"pattern": ID_PATTERN},
            "additionalProperties": item}


def text(desc: str) -> dict:
    return {"type": "string", "description": desc}


def qty(desc: str, dim: str, positive: bool = False, example: str = "") -> dict:
    out = {"type": "string", "description": f"{desc} (a quantity with unit, e.g. '{example}')", "x-dimension": dim}
    if positive:
        out["x-positive"] = True
    return out


def ref_list(desc: str) -> dict:
    return {"type": "array", "description": desc, "items": {"type": "string"}, "uniqueItems": True}


def time_dist(desc: str, positive: bool = False) -> dict:
    return {
        "type": ["string", "object"], "description": f"{desc}: a time ('10 ms') or {{uniform: {{min, max}}}}",
        "x-dimension": "time", "properties": {
            "uniform": obj("uniformly distributed between min and max (inclusive, integer ns)", {
                "min": qty("smallest value", "time", example="5 ms"),
                "max": qty("largest value", "time", example="10 ms"),
            }, ("min", "max"))},
        "required": ["uniform"], "additionalProperties": False,
        "x-message": "must be a time such as '10 ms' or {uniform: {min: 5 ms, max: 10 ms}}",
    } | ({"x-positive": True} if positive else {})


def value_dist(desc: str, dim: str, example: str) -> dict:
    q = lambda d: qty(d, dim, example=example)  # noqa: E731
    return {
        "type": ["string", "object"], "x-dimension": dim, "minProperties": 1, "maxProperties": 1,
        "description": f"{desc}: a value ('{example}') or one of the distributions uniform, normal, choice",
        "properties": {
            "uniform": obj("uniform between min and max", {"min": q("lower bound"), "max": q("upper bound")},
                           ("min", "max")),
            "normal": obj("normal, truncated to [min, max] when given", {
                "mean": q("mean"), "sd": q("standard deviation"), "min": q("truncation lower bound"),
                "max": q("truncation upper bound")}, ("mean", "sd")),
            "choice": obj("one of the values per run, optionally weighted", {
                "values": {"type": "array", "description": "the values", "items": q("a value"), "minItems": 1},
                "weights": {"type": "array", "description": "relative weights, one per value (default equal)",
                            "items": {"type": "number", "minimum": 0}, "minItems": 1},
            }, ("values",)),
        },
        "additionalProperties": False,
        "x-message": f"must be a value such as '{example}' or one of {{uniform: ...}}, {{normal: ...}}, {{choice: ...}}",
    }


def _params(spec) -> dict:
    props, required = {}, []
    for p in spec.params:
        if p.dimension == "probability":
            props[p.name] = {"type": "number", "description": p.description, "exclusiveMinimum": 0, "maximum": 1}
        else:
            example = {"time": "90 ms", "length": "136.44 m"}.get(p.dimension, "1")
            props[p.name] = qty(p.description, p.dimension, example=example)
        if p.default is None:
            required.append(p.name)
    return obj(f"parameters of behavior {spec.name}", props, tuple(required))


def _constraint() -> dict:
    t = lambda d: qty(d, "time", example="800 ms")  # noqa: E731
    kinds = {
        "latency": ({"from": text("step"), "to": text("step"), "min": t("lower bound of t(to) - t(from)"),
                     "max": t("upper bound of t(to) - t(from)")}, ("from", "to")),
        "deceleration": ({"from": text("step"), "to": text("step"),
                          "min": qty("least mean deceleration", "acceleration", example="4 m/s^2")},
                         ("from", "to", "min")),
        "detection": ({"from": text("step"), "to": text("step"),
                       "within": t("to must occur no later than this after from")}, ("from", "to", "within")),
        "quantity": ({"step": text("step"), "quantity": text("quantity")}, ("step", "quantity")),
    }
    branches = []
    for kind, (props, required) in kinds.items():
        then = {"required": list(required), "propertyNames": {"enum": ["kind", *props] + (
            ["min", "max"] if kind == "quantity" else [])}, "properties": props}
        branches.append({"if": {"properties": {"kind": {"const": kind}}}, "then": then})
    for quantity, dim in QUANTITY_DIMENSIONS.items():
        ex = f"0 {SI_UNIT[dim]}"
        branches.append({"if": {"properties": {"kind": {"const": "quantity"}, "quantity": {"const": quantity}}},
                         "then": {"properties": {"min": qty("lower bound", dim, example=ex),
                                                 "max": qty("upper bound", dim, example=ex)}}})
    return obj("the timing (or physical) constraint on event-chain steps", {
        "kind": {"type": "string", "description": "latency, deceleration, quantity or detection",
                 "enum": ["latency", "deceleration", "quantity", "detection"]},
        "from": text("the step where the measured interval starts"),
        "to": text("the step where the measured interval ends"),
        "step": text("quantity: the step at which the quantity is recorded"),
        "quantity": {"type": "string", "description": "quantity: what is recorded (gap in m, speed in m/s)",
                     "enum": list(QUANTITIES)},
        "min": text("lower bound (a time, an acceleration, or the quantity's unit)"),
        "max": text("upper bound (a time or the quantity's unit)"),
        "within": text("detection: the time within which 'to' must follow 'from'"),
    }, ("kind",), allOf=branches)


def _observes() -> dict:
    return obj("what a white-box step observes: a function event or a scenario event", {
        "function": text("the observed function's id"),
        "event": text("activation, output, or an event of the function's behavior"),
        "at": {"type": "string", "description": "instant of a behavior event's job: output (default) or activation",
               "enum": ["output", "activation"]},
        "scenario": {"type": "string", "description": "a scenario event", "enum": list(SCENARIO_EVENTS)},
    }, (), **{"if": {"required": ["scenario"]}, "then": {"propertyNames": {"enum": ["scenario"]}},
              "else": {"required": ["function", "event"]}})


def _function() -> dict:
    branches = [{"if": {"properties": {"behavior": {"const": name}}, "required": ["behavior"]},
                 "then": {"properties": {"params": _params(spec)}}} for name, spec in BEHAVIORS.items()]
    periodic = obj("activated at phase + k * period", {
        "period": qty("activation period", "period", True, "100 ms"),
        "frequency": qty("activation frequency", "period", True, "10 Hz"),
        "phase": time_dist("offset of the first activation, or 'random' (uniform in [0, period))") | {
            "x-literals": ["random"]},
    }, (), oneOf=[{"required": ["period"]}, {"required": ["frequency"]}],
        **{"x-message": "give exactly one of 'period' and 'frequency'"})
    return obj("a function allocated to a component, implemented by a library behavior", {
        "title": text("display name"),
        "description": text("free text"),
        "component": text("id of the component it runs on"),
        "behavior": {"type": "string", "description": "built-in behavior, see docs/model-format.md",
                     "enum": list(BEHAVIORS)},
        "params": {"type": "object", "description": "the behavior's parameters (quantities with units)"},
        "activation": {"type": ["string", "object"], "description": "'triggered' (by an input) or {periodic: ...}",
                       "pattern": "^triggered$", "properties": {"periodic": periodic},
                       "required": ["periodic"], "additionalProperties": False,
                       "x-message": "must be 'triggered' or {periodic: {frequency: 10 Hz, phase: random}}"},
        "execution": time_dist("execution time of one job (default 0 ms)"),
        "inputs": ref_list("ids of the functions whose output it reads (data flow)"),
    }, ("component", "behavior", "activation"), allOf=branches)


def _requirement() -> dict:
    return obj("a requirement of the ontology", {
        "level": {"type": "string", "description": "LREQ, TREQ, ECREQ or budget", "enum": list(LEVELS)},
        "title": text("short name"),
        "text": text("the requirement's wording"),
        "rationale": text("why it holds or how it was derived"),
        "derives_from": {**ref_list("parents: paragraph ids (LREQ) or requirement ids"), "minItems": 1},
        "constraint": _constraint(),
        "acceptance": obj("when the constraint counts as met over the Monte Carlo runs", {
            "max_violation_rate": {"type": "number", "description": "largest tolerated violation rate, 0 = never",
                                   "minimum": 0, "maximum": 1},
            "confidence": {"type": "number", "description": "confidence level of the interval (default 0.95)",
                           "exclusiveMinimum": 0, "exclusiveMaximum": 1},
        }),
    }, ("level", "derives_from"))


def _chain() -> dict:
    step = obj("a step: a named event of the chain", {
        "description": text("what happens at this step"),
        "depends_on": ref_list("steps it causally depends on (same chain)"),
        "observes": _observes(),
    })
    return obj("an event chain", {
        "title": text("display name"),
        "description": text("free text"),
        "view": {"type": "string", "description": "black-box (system boundary) or white-box (functions)",
                 "enum": ["black-box", "white-box"]},
        "refines": text("white-box: id of the black-box chain it refines"),
        "realizes": idmap("white-box: black-box step id -> white-box step that realizes it",
                          text("a white-box step id")),
        "steps": {**idmap("steps by id, in causal order", step), "minProperties": 1},
    }, ("view", "steps"))


TOP_REQUIRED = ("aebcheck", "name", "requirements", "chains", "components", "functions", "scenario", "vehicle")


def _document() -> dict:
    """The schema of a complete (composed) model document."""
    paragraph = obj("a digitized paragraph", {
        "title": text("heading"), "text": text("the paragraph's text (or a faithful paraphrase)"),
        "confirmed": {"type": "boolean", "description": "false when the number is unverified (default true)"},
    }, ("text",))
    return {
        "type": "object",
        "description": "a complete model (or the composition of a model and what it extends)",
        "additionalProperties": False,
        "properties": {
            "aebcheck": {"description": "format version", "const": 1},
            "extends": text("a model file this one extends (relative path); mappings merge, the rest is replaced"),
            "name": {"type": "string", "description": "identifier of the model", "pattern": r"^[A-Za-z0-9_.-]+$"},
            "title": text("display name"),
            "description": text("free text"),
            "regulations": idmap("regulations by id", obj("a regulation", {
                "title": text("official title"), "series": text("series of amendments"),
                "paragraphs": idmap("digitized paragraphs by id, e.g. 'UN-R131 5.2.1'", paragraph),
            })),
            "requirements": idmap("requirements by id (LREQ, TREQ, ECREQ, budgets)", _requirement()),
            "chains": idmap("event chains by id", _chain()),
            "components": idmap("hardware components by id", obj("a component", {
                "kind": {"type": "string", "description": "sensor, ecu, actuation-ecu or gateway",
                         "enum": ["sensor", "ecu", "actuation-ecu", "gateway"]},
                "title": text("display name"),
            }, ("kind",))),
            "links": idmap("communication links by id", obj("a link between components", {
                "from": text("source component"), "to": text("target component"),
                "latency": time_dist("transfer latency (default 0 ms)"),
            }, ("from", "to"))),
            "functions": idmap("functions by id", _function()),
            "scenario": obj("the traffic scenario", {
                "description": text("free text"),
                "ego": obj("the ego vehicle", {"speed": value_dist("initial speed", "speed", "30 m/s")},
                           ("speed",)),
                "object": obj("the object ahead", {
                    "kind": {"type": "string", "description": "stationary", "enum": ["stationary"]}}),
            }, ("ego",)),
            "vehicle": obj("ego vehicle dynamics", {"braking": obj("two-phase braking profile", {
                "a_const": qty("constant deceleration after the ramp", "acceleration", True, "4 m/s^2"),
                "t_response": qty("duration of the linear ramp", "time", False, "0.6 s"),
            }, ("a_const", "t_response"))}, ("braking",)),
            "simulation": obj("Monte Carlo settings", {
                "runs": {"type": "integer", "description": "number of runs", "minimum": 1, "maximum": MAX_RUNS},
                "seed": {"type": "integer", "description": "random seed", "minimum": 0, "maximum": 2**63 - 1},
                "horizon": qty("simulated time per run", "time", True, "30 s"),
            }),
        },
        "required": list(TOP_REQUIRED),
    }


def _partial(node: object) -> object:
    """The same schema without required keys: a file with ``extends`` names only
    what it changes. ``if`` conditions keep theirs (they select a branch)."""
    if isinstance(node, list):
        return [_partial(v) for v in node]
    if not isinstance(node, dict):
        return node
    return {k: (v if k == "if" else _partial(v)) for k, v in node.items() if k not in ("required", "oneOf")}


def model_schema() -> dict:
    """The draft-07 schema of a model file: complete, or partial when it ``extends``
    another (the loader validates the composed document against the complete one)."""
    full = _document()
    return {
        "$schema": "http://json-schema.org/draft-07/schema#",
        "$id": SCHEMA_ID,
        "title": "aebcheck model",
        "description": "An ADAS function's requirements, event chains and architecture (docs/model-format.md).",
        "definitions": {"complete": full, "extending": _partial(full)},
        "if": {"type": "object", "required": ["extends"]},
        "then": {"$ref": "#/definitions/extending"},
        "else": {"$ref": "#/definitions/complete"},
    }


def dumps() -> str:
    return json.dumps(model_schema(), indent=2, ensure_ascii=False) + "\n"


def main() -> None:
    root = Path(__file__).resolve().parents[2]
    for target in (root / "schemas" / "model.schema.json", root / "aebcheck" / "data" / "model.schema.json"):
        target.write_text(dumps(), encoding="utf-8")
        print(f"wrote {target}")


if __name__ == "__main__":
    main()
