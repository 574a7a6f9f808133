"""Shared fixtures: Results from a synthetic batch through the real analysis."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))
from synthetic import (
    HOSTILE,
    synthetic_results,
)


@pytest.fixture(scope="session")
def results():
    return synthetic_results()


@pytest.fixture(scope="session")
def hostile_results():
    return synthetic_results(title=HOSTILE)


@pytest.fixture(scope="session")
def dossier_dir(tmp_path_factory, results):
    from aebcheck.report import write_dossier

    out = tmp_path_factory.mktemp("dossier")
    write_dossier(results, out)
    return out
