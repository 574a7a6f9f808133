"""The HTML dossier in headless Chromium: loads without console errors, figures
are in the rendered DOM, and the screenshot is a real page (not blank).

Without a chromium binary the tests are skipped, unless AEBCHECK_REQUIRE_CHROMIUM=1
(CI sets it): then a missing browser fails them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import pytest

from aebcheck.report.render import interval

from png import distinct_colours
from synthetic import ROOT

CHROMIUM = next((shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome") if shutil.which(n)), None)
REQUIRED = os.environ.get("AEBCHECK_REQUIRE_CHROMIUM") == "1"
BASELINE = ROOT / "reports" / "aeb_highway_baseline" / "dossier.html"


@pytest.fixture(scope="module")
def chromium():
    if CHROMIUM is None:
        if REQUIRED:
            pytest.fail("AEBCHECK_REQUIRE_CHROMIUM=1 but no chromium binary on PATH (Debian package 'chromium')")
        pytest.skip("no chromium binary on PATH (Debian package 'chromium')")
    return CHROMIUM


def _chromium(binary, tmp_path, *args: str) -> subprocess.CompletedProcess:
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        f"--user-data-dir={tmp_path / 'profile'}",
    ]
    return subprocess.run([binary, *flags, *args], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize("which", ["synthetic", "baseline"])
def test_dossier_loads_renders_and_screenshots(which, chromium, dossier_dir, tmp_path):
    page = dossier_dir / "dossier.html" if which == "synthetic" else BASELINE
    url = page.as_uri()
    dom = _chromium(chromium, tmp_path, "--enable-logging=stderr", "--v=0", "--dump-dom", url)
    assert dom.returncode == 0, dom.stderr[-2000:]
    console = [ln for ln in dom.stderr.splitlines() if "CONSOLE" in ln or "Uncaught" in ln]
    assert not console, console
    assert dom.stdout.count("<svg") >= 12 and 'id="sec-evidence"' in dom.stdout and 'id="sec-analytic"' in dom.stdout
    if which == "baseline":  # the done-when path: paragraph -> ECREQ-2, its histogram, verdict, root cause
        assert 'id="para-un-r131-5-2-1-1"' in dom.stdout and 'id="fig-req-ecreq-2-histogram"' in dom.stdout
        ev = dom.stdout[dom.stdout.index('id="req-ecreq-2"') :]
        ev = ev[: ev.index("</article>")]
        data = json.loads((BASELINE.parent / "results.json").read_text(encoding="utf-8"))
        ecreq2 = next(r for r in data["requirements"] if r["id"] == "ECREQ-2")
        assert ecreq2["verdict"] == "fail" and interval(ecreq2["interval"]) in ev
        assert 'badge fail">fail' in ev and ">ACQ-BUDGET</a> (Acquisition budget)" in ev
    shot = tmp_path / "dossier.png"
    run = _chromium(chromium, tmp_path, f"--screenshot={shot}", "--window-size=1280,2000", "--hide-scrollbars", url)
    assert run.returncode == 0 and shot.is_file(), run.stderr[-2000:]
    data = shot.read_bytes()
    assert len(data) > 50_000
    assert distinct_colours(data) > 64  # text antialiasing, badges and the rate chart
