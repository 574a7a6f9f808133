"""Models whose violations are driven by an execution time, for the importance-sampling
tests (``test_tilted_execution.py``, ``tests/analysis/test_rare_execution.py``,
``tests/cli/test_run_rare_execution.py``)."""

from __future__ import annotations

from pathlib import Path

import yaml

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"


def baseline_doc() -> dict:
    with open(BASELINE, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def wcet_tail(weight: float) -> dict:
    """The baseline with object detection on a core of the radar, triggered by the sensor,
    taking 10 ms, or 40 ms with probability ``weight``; ECREQ-3 bounds acquired -> detected
    by 10 ms (violated exactly when the job that forwards the first detection is slow)."""
    doc = baseline_doc()
    doc["components"]["radar"]["cores"] = {"c0": {}}
    od = doc["functions"]["object_detection"]
    od.pop("activation")
    od["execution"] = {"empirical": {"values": ["10 ms", "40 ms"], "weights": [1 - weight, weight]}}
    doc["tasks"] = {"od": {"core": "c0", "priority": 5, "activation": "triggered", "runnables": ["object_detection"]}}
    doc["requirements"]["ECREQ-3"] = {
        "level": "ECREQ",
        "title": "Detection forwarded in time",
        "text": "Object detection forwards the acquired object within 10 ms.",
        "derives_from": ["TREQ-2"],
        "constraint": {"kind": "latency", "from": "acquired", "to": "detected", "max": "10 ms"},
        "acceptance": {"max_violation_rate": 1e-4, "confidence": 0.95},
    }
    return doc


def slow_prediction() -> dict:
    """The baseline with trajectory prediction taking uniform [20, 40] ms (a function the
    engine runs) and TRJ-BUDGET (tracking -> predicted <= 30 ms) as an ECREQ."""
    doc = baseline_doc()
    doc["functions"]["trajectory_prediction"]["execution"] = {"uniform": {"min": "20 ms", "max": "40 ms"}}
    trj = doc["requirements"]["TRJ-BUDGET"]
    trj.update(level="ECREQ", derives_from=["TREQ-2"], acceptance={"max_violation_rate": 0.01, "confidence": 0.95})
    return doc
