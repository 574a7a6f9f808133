"""Verdicts per requirement and the roll-up to paragraphs."""

from __future__ import annotations

import pytest

from aebcheck.analysis.evaluate import evaluate
from aebcheck.analysis.verdicts import combine, compliant, decide, roll_up
from aebcheck.model.types import Acceptance, LatencyConstraint
from aebcheck.sim.trace import NEVER

MS = 1_000_000


def _ev(batch_of, violating: int, fine: int, missing: int = 0):
    leads = [700 * MS] * violating + [900 * MS] * fine + [NEVER] * missing
    return evaluate(
        LatencyConstraint(from_step="t1", to_step="t2", min_ns=800 * MS),
        batch_of({"t1": [0] * len(leads), "t2": leads}),
    )


def test_decide_counts_missing_as_violations(batch_of):
    d = decide(_ev(batch_of, 3, 995, missing=2), Acceptance(0.01, 0.95))
    assert (d.runs, d.violations, d.missing) == (1000, 5, 2)
    assert d.violation_rate == 0.005 and d.verdict == "inconclusive"
    assert d.runs_to_decide is not None and d.runs_to_decide > 1000


def test_decide_pass_fail_and_zero_tolerance(batch_of):
    assert decide(_ev(batch_of, 0, 1000), Acceptance(0.01, 0.95)).verdict == "pass"
    fail = decide(_ev(batch_of, 100, 900), Acceptance(0.01, 0.95))
    assert fail.verdict == "fail" and fail.runs_to_decide is None and fail.interval[0] > 0.01
    zero = decide(_ev(batch_of, 0, 1000), Acceptance(0.0, 0.95))
    assert zero.verdict == "pass" and zero.interval[1] == pytest.approx(1 - 0.025 ** (1 / 1000))
    assert decide(_ev(batch_of, 1, 999), Acceptance(0.0, 0.95)).verdict == "fail"


def test_combine():
    assert combine(["pass", "pass"]) == "complies"
    assert combine(["pass", "fail", "inconclusive"]) == "does-not-comply"
    assert combine(["pass", "inconclusive"]) == "not-demonstrated"
    assert combine([]) == "not-demonstrated"


def test_roll_up_through_the_tree():
    parents = {
        "LREQ-1": ("P1",),
        "TREQ-1": ("LREQ-1",),
        "E1": ("TREQ-1",),
        "E2": ("TREQ-1",),
        "LREQ-2": ("P2",),
        "E3": ("LREQ-2",),
        "BUDGET": ("E1",),
    }
    deciding = {"E1": "pass", "E2": "pass", "E3": "fail"}
    assert roll_up("P1", parents, deciding) == ("complies", ("E1", "E2"))
    assert roll_up("P2", parents, deciding) == ("does-not-comply", ("E3",))
    assert roll_up("P3", parents, deciding) == ("not-demonstrated", ())
    assert roll_up("P1", parents, {**deciding, "E2": "inconclusive"})[0] == "not-demonstrated"


def test_compliant():
    assert compliant(["pass", "pass"]) and not compliant(["pass", "inconclusive"])
    assert compliant(["pass", "inconclusive"], allow_inconclusive=True)
    assert not compliant(["fail"], allow_inconclusive=True)
