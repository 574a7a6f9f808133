"""Budget sums along the white-box path (hand-computed from the baseline)."""

from pathlib import Path

from aebcheck.model import load_model
from aebcheck.model.semantics import budget_paths

ROOT = Path(__file__).resolve().parents[2]
BASELINE = ROOT / "models" / "aeb_highway_baseline.yaml"


def test_baseline_warning_budget_sum():
    (path,) = budget_paths(load_model(BASELINE))
    assert path.requirement == "WRN-BUDGET"
    assert path.steps == ("in_range", "acquired", "detected", "tracking", "predicted", "warned")
    assert [s.budget for s in path.segments] == ["ACQ-BUDGET", "DET-BUDGET", None, "TRJ-BUDGET", None]
    assert (path.sum_ns, path.limit_ns, path.slack_ns) == (490_000_000, 800_000_000, 310_000_000)  # 450+10+30
    assert not path.exceeded
    assert path.describe() == (
        "budgets along in_range -> acquired -> detected -> tracking -> predicted -> warned: "
        "sum 490 ms of 800 ms (slack 310 ms); unbudgeted segments: detected -> tracking, "
        "predicted -> warned"
    )


def test_black_box_endpoints_resolve_to_their_realization(variant):
    # ECREQ-2 gets a max from t0 (in_range) to t1 (warned); WRN-BUDGET now derives from ECREQ-2 only
    _, _, model, problems = variant(
        "{kind: latency, from: t1, to: t2, min: 800 ms}", "{kind: latency, from: t0, to: t1, max: 2 s}"
    )
    assert model is not None, [str(p) for p in problems]
    (ecreq,) = [p for p in budget_paths(model) if p.requirement == "ECREQ-2"]
    assert ecreq.steps == ("in_range", "warned") and ecreq.sum_ns == 800_000_000


def test_exceeding_sum_is_an_error(variant):
    _path, text, model, problems = variant("max: 450 ms}", "max: 800 ms}")
    assert model is None
    (p,) = problems
    assert "sum 840 ms of 800 ms (slack -40 ms)" in p.message and "exceed the end-to-end max by 40 ms" in p.message
    assert p.line == text[: text.index("to: warned, max: 800 ms")].count("\n") + 1
