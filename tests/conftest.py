"""Fixtures for tests of more than one package."""

from __future__ import annotations

import os
import stat

import pytest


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
