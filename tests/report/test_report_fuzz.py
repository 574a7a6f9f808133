"""Fuzz of ``aebcheck report``: a mutated results.json is refused (exit 2, with the
JSON pointer) or rendered into a whole, well-formed dossier; it never raises."""

from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aebcheck.analysis.results import Results, ResultsError
from aebcheck.report.write import FORMATS, render_dossier

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fuzz import mutated, paths

ROOT = Path(__file__).resolve().parents[2]
TEXT = (ROOT / "reports" / "aeb_highway_baseline" / "results.json").read_text(encoding="utf-8")
BASE = json.loads(TEXT)
PATHS = paths(BASE)
#: text-level damage that data mutations cannot express
TEXT_DAMAGE = [
    lambda t: t.replace('"runs": ', '"runs": NaN, "x": ', 1),
    lambda t: t.replace('"seed": ', '"seed": ' + "7" * 5000 + ', "x": ', 1),
    lambda t: t.replace('"analytic": ', '"analytic": ' + '{"a": ' * 5000 + "1" + "}" * 5000 + ', "x": ', 1),
    lambda t: t.replace('"title": "', '"title": "\\udc80', 1),
    lambda t: t.replace('"title": "', '"title": "\x07', 1),  # a raw control character: not JSON
    lambda t: t[: len(t) // 2],
    lambda t: t.replace("1", "-1"),
    lambda t: t.replace('": 0.0,', '": 1e999,', 3),
]


def _refused_or_rendered(text: str) -> str:
    """What ``aebcheck report`` does in memory: "refused" (exit 2) or "rendered" (exit 0)."""
    try:
        results = Results.from_json(text)
    except ResultsError as exc:
        message = str(exc)
        assert message and "malformed results.json" not in message, message  # the check caught it, not a guard
        assert not any(c in message for c in "\x00\x07\x1b\ud800\udc80"), message
        return "refused"
    files = render_dossier(results, Path("dossier"), FORMATS)  # in memory: nothing is written
    ET.fromstring(files["junit.xml"])  # well-formed
    for name in ("dossier.html", "dossier.md"):
        text = files[name].decode("utf-8")
        assert "\x00" not in text and "\x1b" not in text
    return "rendered"


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=mutated(BASE, PATHS), ascii_only=st.booleans())
def test_mutated_results_are_refused_or_rendered_never_raise(data, ascii_only):
    # not ASCII: a lone surrogate reaches Results.from_json raw (a file could not hold it)
    _refused_or_rendered(json.dumps(data, indent=1, ensure_ascii=ascii_only, allow_nan=True))


@pytest.mark.parametrize("damage", TEXT_DAMAGE)
def test_damaged_results_text_is_refused(damage):
    assert _refused_or_rendered(damage(TEXT)) == "refused"


def test_the_unmutated_results_render():
    """The fuzz starts from a file that passes (else it would test only the refusal)."""
    assert _refused_or_rendered(TEXT) == "rendered"
