"""Helpers: the baseline model as text, and variants of it written to tmp_path."""

from __future__ import annotations

from pathlib import Path

import pytest

from aebcheck.model import check_model

ROOT = Path(__file__).resolve().parents[2]
BASELINE = ROOT / "models" / "aeb_highway_baseline.yaml"


def line_of(text: str, needle: str) -> int:
    """1-based line of the first occurrence of ``needle``."""
    return text[: text.index(needle)].count("\n") + 1


@pytest.fixture
def variant(tmp_path):
    """``variant(old, new, ...)`` -> (path, text, model, problems) of the baseline with replacements."""

    def make(*pairs: str, overrides=None):
        text = BASELINE.read_text(encoding="utf-8")
        for old, new in zip(pairs[::2], pairs[1::2], strict=True):
            assert old in text, old
            text = text.replace(old, new, 1)
        path = tmp_path / "variant.yaml"
        path.write_text(text, encoding="utf-8")
        model, problems = check_model(path, overrides)
        return str(path), text, model, [p for p in problems if p.severity == "error"]

    return make
