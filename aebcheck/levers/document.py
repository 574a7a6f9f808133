"""``sweep.json`` and ``optimize.json``: plain, versioned documents of levers' evidence.

The format is specified by ``schemas/sweep.schema.json`` (a copy ships in
``aebcheck/data``). The bytes are deterministic for the same model, levers and
seed, apart from ``created``, which is ``SOURCE_DATE_EPOCH`` when that is set
(reproducible builds' convention, as for ``results.json``) and the current UTC
time otherwise. Floats are written by ``json`` (shortest round-trip repr).
"""

from __future__ import annotations

import json
from dataclasses import asdict
from typing import Any, cast

from aebcheck import __version__
from aebcheck.analysis import created_timestamp
from aebcheck.analysis.verdicts import Decision
from aebcheck.levers.grid import Lever, Value
from aebcheck.levers.optimize import Optimum
from aebcheck.levers.sweep import ConfigurationResult, Sweep

FORMAT = 1
SCHEMA_ID = "urn:aebcheck:schema:sweep:1"  #: the $id of schemas/sweep.schema.json


def _value(v: Value) -> dict[str, Any]:
    """A lever value: its text, and its SI number (float) when it has one."""
    out: dict[str, Any] = {"text": v.text}
    if v.si is not None:
        out["si"] = float(v.si)
        out["dimension"] = v.dimension
    return out


def _lever(lever: Lever) -> dict[str, Any]:
    return {"path": lever.path, "unit": lever.unit, "values": [_value(v) for v in lever.values]}


def _decision(rid: str, level: str, d: Decision, method: str = "mc") -> dict[str, Any]:
    """Every field of the :class:`Decision`, in its order, after the requirement's id and level;
    ``method`` last, only when not the Monte Carlo (``optimize --method exact``)."""
    out = {"id": rid, "level": level, **asdict(d), "interval": list(d.interval)}
    return out if method == "mc" else {**out, "method": method}


def _cases(r: ConfigurationResult) -> dict[str, Any]:
    """A point's test matrix (only for a model with test cases: other documents keep
    their bytes): the ids of the cases that do not pass, and each case's verdict and
    decisions."""
    if not r.cases:
        return {}
    return {
        "failing_test_cases": list(r.failing_cases),
        "test_cases": [
            {
                "id": c.id,
                "verdict": c.verdict,
                "requirements": [_decision(o.id, o.level, o.decision) for o in c.outcomes],
            }
            for c in r.cases
        ],
    }


def _result(r: ConfigurationResult) -> dict[str, Any]:
    return {
        "index": r.configuration.index,
        "values": {path: v.text for path, v in r.configuration.values},
        "model_sha256": r.model_sha256,
        "runs": r.runs,
        "verdict": r.verdict,
        "requirements": [_decision(o.id, o.level, o.decision) for o in r.outcomes],
        **_cases(r),
    }


def _head(kind: str, model_path: str, sha256: str, seed: int, name: str | None = None) -> dict[str, Any]:
    model = {"path": model_path, "sha256": sha256} | ({"name": name} if name is not None else {})
    return {
        "format": FORMAT,
        "kind": kind,
        "tool": {"name": "aebcheck", "version": __version__},
        "created": created_timestamp(),
        "model": model,
        "seed": seed,
        "common_random_numbers": True,
    }


def sweep_document(sweep: Sweep) -> dict[str, Any]:
    """The ``sweep.json`` document of a finished sweep."""
    doc = _head("sweep", sweep.model_path, sweep.model_sha256, sweep.seed, sweep.model_name)
    doc.update(
        {
            "runs": sweep.runs,
            "levers": [_lever(lever) for lever in sweep.levers],
            "requirements": [
                {
                    "id": r.id,
                    "level": r.level,
                    "title": r.title,
                    "max_violation_rate": r.max_violation_rate,
                    "confidence": r.confidence,
                }
                for r in sweep.requirements
            ],
        }
    )
    if sweep.test_cases:  # the test matrix, only where the model has one
        doc["test_cases"] = [
            {"id": c.id, "title": c.title, "paragraphs": list(c.paragraphs), "requirements": list(c.requirements)}
            for c in sweep.test_cases
        ]
    doc["configurations"] = [_result(r) for r in sweep.results]
    return doc


def optimize_document(opt: Optimum) -> dict[str, Any]:
    """The ``optimize.json`` document: the search's points (in evaluation order) and its answer."""
    doc = _head("optimize", opt.model_path, opt.model_sha256, opt.seed)
    b = opt.boundary
    text = lambda i: None if i is None else opt.candidates[i].text  # noqa: E731
    doc.update(
        {
            "lever": {"path": opt.path, "values": [_value(v) for v in opt.candidates]},
            "goal": opt.goal,
            "runs": opt.runs,
            "max_runs": opt.max_runs,
            **({"test_cases": list(opt.test_cases)} if opt.test_cases else {}),
            "result": {
                "found": text(b.found),
                "neighbour": text(b.neighbour),
                "last_fail": text(b.last_fail),
                "narrowed": b.narrowed,
                "monotone": b.monotone,
                "statement": opt.statement(),
            },
            "evaluations": [
                {
                    "value": opt.candidates[p.index].text,
                    "runs": p.runs,
                    "verdict": p.verdict,
                    "requirements": [
                        _decision(o.id, o.level, o.decision, o.method)
                        # the optimizer's points carry their configuration's result
                        for o in cast(ConfigurationResult, p.detail).outcomes
                    ],
                    **_cases(cast(ConfigurationResult, p.detail)),
                }
                for p in b.points
            ],
        }
    )
    return doc


def dumps(doc: dict[str, Any]) -> str:
    """Canonical text: two-space indent, keys in document order, trailing newline."""
    return json.dumps(doc, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
