"""Fuzz of the model layer: a mutated model (its YAML tree, or a ``--set``) gives a
model or ``ModelError`` problems, never another exception."""

from __future__ import annotations

import sys
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aebcheck.model import ModelError, load_model

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from fuzz import HOSTILE_TEXT, mutated, paths, scalars

ROOT = Path(__file__).resolve().parents[2]
BASE = yaml.safe_load((ROOT / "models" / "aeb_highway_baseline.yaml").read_text(encoding="utf-8"))
PATHS = paths(BASE)
DOTTED = [".".join(map(str, p)) for p in PATHS[1:]]


def _dump(data: object) -> str:
    """YAML text of ``data``; strings a file cannot hold raw are written as escapes."""
    return yaml.safe_dump(data, allow_unicode=False, sort_keys=False, width=10**6)


def _check(path: Path, overrides: dict | None = None) -> None:
    """``load_model`` (what ``aebcheck validate`` and every command call) returns a
    model or raises ``ModelError`` with problems that quote nothing raw."""
    try:
        load_model(path, overrides)
    except ModelError as exc:
        assert exc.problems and all(p.severity == "error" and p.line >= 0 and p.message for p in exc.problems)
        assert not any(c in str(p) for p in exc.problems for c in "\x00\x1b\ud800\udc80")


FAST = settings(
    max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
)


@FAST
@given(data=mutated(BASE, PATHS))
def test_mutated_model_gives_a_model_or_problems(tmp_path, data):
    path = tmp_path / "fuzz.yaml"
    path.write_text(_dump(data), encoding="utf-8")
    _check(path)


@FAST
@given(
    path=st.sampled_from(DOTTED) | st.sampled_from(HOSTILE_TEXT),
    value=scalars.map(str)
    | st.sampled_from(
        [*HOSTILE_TEXT, "[1, 2]", "{a: 1}", '"\\ud800"', '"\\x1b"', "&a [*a]", "!!python/object:os.system x", "- ["]
    ),
)
def test_mutated_override_gives_a_model_or_problems(tmp_path, path, value):
    _check(ROOT / "models" / "aeb_highway_baseline.yaml", {path: value})
