"""``aebcheck run --rare`` on a model whose rare violation is an execution time's tail: the
terminal names the biased execution time, the outputs carry its law."""

from __future__ import annotations

import json

import yaml
from typer.testing import CliRunner

from aebcheck.cli import app
from tests.sim.execution_models import BASELINE, wcet_tail

EPOCH = {"SOURCE_DATE_EPOCH": "1759276800", "COLUMNS": "200"}


def test_rare_biases_the_execution_time_and_says_so(tmp_path, monkeypatch):
    import aebcheck.analysis.rare as rare

    monkeypatch.setattr(rare, "PILOT_RUNS", 300)  # the cross-entropy stages, cheaper than 1000 runs each
    model = tmp_path / "tail.yaml"
    model.write_text(yaml.safe_dump(wcet_tail(1e-5), sort_keys=False), encoding="utf-8")
    args = ["run", str(model), "--runs", "500", "--jobs", "2", "--method", "mc", "--rare", "--out", str(tmp_path / "d")]
    res = CliRunner().invoke(app, args, env=EPOCH)
    line = next((s for s in res.stdout.splitlines() if s.startswith("ECREQ-3: pass by importance sampling")), None)
    assert line is not None, res.output
    # grouped by name on the terminal: no list of the values' probabilities
    assert "execution object_detection" in line and "value 40 ms" not in line
    assert "bias defensive mixture nominal share 0.1, " in line  # the final runs' mixture is shown
    data = json.loads((tmp_path / "d" / "results.json").read_text(encoding="utf-8"))
    d = next(e for e in data["requirements"] if e["id"] == "ECREQ-3")["decision"]
    assert d["method"] == "importance-sampling" and d["interval"][0] <= 1e-5 <= d["interval"][1] < 1e-4
    assert d["bias"]["execution object_detection value 40 ms"] > 0.5  # the slow value made likely
    assert d["bias"]["defensive mixture nominal share"] == 0.1


def test_dask_gives_the_bytes_of_a_local_run(tmp_path, monkeypatch):
    import aebcheck.analysis.rare as rare
    from tests.extras import extra

    extra("distributed")
    monkeypatch.setattr(rare, "PILOT_RUNS", 200)  # the pilot runs are counted here; the workers get the chunks
    model = tmp_path / "tail.yaml"
    model.write_text(yaml.safe_dump(wcet_tail(1e-5), sort_keys=False), encoding="utf-8")
    common = ["run", str(model), "--runs", "200", "--method", "mc", "--rare", "-q"]
    local = CliRunner().invoke(app, [*common, "--jobs", "1", "--json", str(tmp_path / "local.json")], env=EPOCH)
    dask = CliRunner().invoke(
        app, [*common, "--executor", "dask", "--jobs", "2", "--json", str(tmp_path / "dask.json")], env=EPOCH
    )
    assert local.exit_code == dask.exit_code, dask.output
    text = (tmp_path / "local.json").read_text(encoding="utf-8")
    assert '"execution object_detection value 40 ms"' in text  # the execution time was biased
    assert text.encode() == (tmp_path / "dask.json").read_bytes()


def test_an_estimate_the_plain_monte_carlo_contradicts_is_not_used(tmp_path, monkeypatch):
    import aebcheck.analysis.rare as rare
    from aebcheck.analysis.methods import IMPORTANCE, MethodDecision

    # a wrong estimate (a bias that misses the violations): 1e-6 where the plain runs see about 6 %
    wrong = MethodDecision(IMPORTANCE, 1e-6, (9e-7, 1.1e-6), "inconclusive", confidence=0.95, runs=300, hits=30)
    monkeypatch.setattr(rare, "importance_decision", lambda *a, **k: (wrong, ""))
    model = tmp_path / "m.yaml"
    doc = yaml.safe_load(BASELINE.read_text(encoding="utf-8"))
    doc["requirements"]["ECREQ-2"]["acceptance"]["max_violation_rate"] = 1e-5
    model.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    args = [
        "run",
        str(model),
        "--runs",
        "300",
        "--jobs",
        "1",
        "--method",
        "mc",
        "--rare",
        "--json",
        str(tmp_path / "r.json"),
    ]
    res = CliRunner().invoke(app, args, env=EPOCH)
    assert "note: ECREQ-2: importance sampling not used: its interval [9e-07, 1.1e-06]" in res.output
    assert "do not overlap" in res.output and res.exit_code == 1  # the Monte Carlo decides: it fails
    data = json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))
    r = next(e for e in data["requirements"] if e["id"] == "ECREQ-2")
    assert r.get("decision") is None and r["verdict"] == "fail"
