"""Fixtures for tests of more than one package: the test behavior plugin, installed; /dev/null."""

from __future__ import annotations

import os
import stat
import sys
import tomllib
from pathlib import Path

import pytest

from aebcheck.model import registry

PLUGINS = Path(__file__).resolve().parent / "data" / "plugins"


def install_shim(project: Path, site: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Make the plugin project ``project`` visible as pip would: its module on
    ``sys.path`` and, in ``site`` (put on ``sys.path``), a ``*.dist-info`` with the
    entry points of its ``pyproject.toml`` (importlib.metadata finds them there)."""
    meta = tomllib.loads((project / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    info = site / f"{meta['name'].replace('-', '_')}-{meta['version']}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {meta['name']}\nVersion: {meta['version']}\n", encoding="utf-8"
    )
    groups = meta.get("entry-points", {})
    (info / "entry_points.txt").write_text(
        "".join(
            f"[{group}]\n" + "".join(f"{name} = {value}\n" for name, value in eps.items()) + "\n"
            for group, eps in groups.items()
        ),
        encoding="utf-8",
    )
    monkeypatch.syspath_prepend(str(project))
    monkeypatch.syspath_prepend(str(site))


@pytest.fixture
def camera_plugin(tmp_path, monkeypatch):
    """``tests/data/plugins/aebcheck_camera_plugin`` installed for the test; yields the
    registry that includes it (discovered afresh, as a new process would)."""
    install_shim(PLUGINS / "aebcheck_camera_plugin", tmp_path / "site", monkeypatch)
    registry.use(None)
    yield registry.current()
    registry.use(None)
    sys.modules.pop("aebcheck_camera_plugin", None)


BASELINE = Path(__file__).resolve().parents[1] / "models" / "aeb_highway_baseline.yaml"
#: the camera's table in the models below: certain up to 120 m, 0.5 at 140 m, 0.25 at its maximum range 160 m
CAMERA_TABLE = "{distances: [120 m, 140 m, 160 m], probabilities: [1, 0.5, 0.25]}"


@pytest.fixture
def camera_model(tmp_path, camera_plugin):
    """``camera_model(phase="random", name=...)``: the baseline model with its sensor
    replaced by the plugin's ``sensor.camera_table`` (:data:`CAMERA_TABLE`), sampling
    at 10 Hz with ``phase``; returns the file's path."""

    def write(phase: str = "random", name: str = "aeb_camera") -> Path:
        text = BASELINE.read_text(encoding="utf-8")
        for old, new in (
            ("behavior: sensor.truncated_exponential", "behavior: sensor.camera_table"),
            ("params: {r_g: 136.44 m, r_max: 160.44 m}", f"params: {CAMERA_TABLE}"),
            ("{periodic: {frequency: 10 Hz, phase: random}}", f"{{periodic: {{frequency: 10 Hz, phase: {phase}}}}}"),
            ("name: aeb_highway_baseline", f"name: {name}"),
        ):
            assert old in text, old
            text = text.replace(old, new, 1)
        path = tmp_path / f"{name}.yaml"
        path.write_text(text, encoding="utf-8")
        return path

    write.table = CAMERA_TABLE
    return write


@pytest.fixture
def dev_null(tmp_path):
    """/dev/null, or as root a node of the same device in tmp_path: a replacing
    write (the defect tested for) then cannot break the machine's /dev/null."""
    if os.geteuid() != 0:
        return "/dev/null"  # /dev is not writable: a defect fails without harm
    node = tmp_path / "null"
    try:
        os.mknod(node, stat.S_IFCHR | 0o666, os.lstat("/dev/null").st_rdev)
        with open(node, "wb") as fh:
            fh.write(b"probe")
    except OSError:
        pytest.skip("cannot make a device node here")
    return str(node)


@pytest.fixture(scope="session")
def _crash_cache(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(autouse=True)
def _crash_reports_in_tmp(_crash_cache, monkeypatch):
    """A defect's report (aebcheck/crash.py) goes to $XDG_CACHE_HOME/aebcheck: in a
    test (and the commands it starts), into a temporary directory, never the user's cache."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(_crash_cache))
