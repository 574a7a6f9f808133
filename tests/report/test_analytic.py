"""The "Analytic vs simulated" section: exact beside Monte Carlo, disagreement as an
error, bounds, design quantities, and what it says when nothing is available."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from aebcheck.analysis import Results
from aebcheck.analysis.analytic.derived import DerivedQuantity
from aebcheck.analysis.assemble import CROSSCHECK_CONFIDENCE, analytic_data, crosscheck
from aebcheck.analysis.results import CrossCheck
from aebcheck.model import load_model
from aebcheck.report.analytic import analytic_section, limit, ms, quantity_value
from aebcheck.report.write import render_dossier

from synthetic import ROOT, synthetic_results


def _section(html: str) -> str:
    part = html[html.index('id="sec-analytic"') :]
    return part[: part.index("</section>")]


def test_crosscheck_uses_the_stricter_interval_and_the_error_bound(results):
    checks = {c.requirement: c for c in results.crosscheck}
    assert set(checks) == {"ECREQ-2", "WRN-BUDGET", "ACQ-BUDGET", "DET-ERROR-RATE"}
    acq = checks["ACQ-BUDGET"]
    entry = next(b for b in results.budgets if b.id == "ACQ-BUDGET")
    assert acq.confidence == CROSSCHECK_CONFIDENCE == 0.999
    assert (acq.violations, acq.runs) == (entry.violations, entry.runs)
    lo, hi = acq.interval  # wider than the verdict's 95 % interval
    assert lo < entry.interval[0] and hi > entry.interval[1]
    # the synthetic sensor detects with p = 0.55 per sample, not the model's p(d): 4.7 % exact
    assert abs(acq.exact - 0.0473057) < 1e-6 and not (lo <= acq.exact <= hi) and not acq.agrees

    # an exact value just outside the interval agrees only within its error bound
    def moved(value: float, error_bound: float) -> CrossCheck:
        an = results.analytic
        rows = tuple(
            dataclasses.replace(c, probability=dataclasses.replace(c.probability, value=value, error_bound=error_bound))
            if c.requirement == "ACQ-BUDGET"
            else c
            for c in an.constraints
        )
        (check,) = [
            c
            for c in crosscheck(dataclasses.replace(an, constraints=rows), results.budgets)
            if c.requirement == "ACQ-BUDGET"
        ]
        return check

    assert moved(hi + 1e-4, 2e-4).agrees
    assert not moved(hi + 1e-4, 5e-5).agrees


def test_section_shows_exact_beside_monte_carlo_and_flags_disagreement_in_red(results, dossier_dir):
    html = (dossier_dir / "dossier.html").read_text()
    sec = _section(html)
    bad = [c for c in results.crosscheck if not c.agrees]
    assert bad, "the synthetic batch must disagree somewhere"
    for c in bad:
        assert f'class="error" role="alert"><strong>Error:</strong> {c.requirement}' in sec
    assert sec.count('badge error">DISAGREES') == len(bad)
    assert "Interval @ 99.9 %" in sec and "6.2164 %" in sec  # ECREQ-2's exact probability
    assert ".badge.error { color: #fff; background: var(--fail)" in html  # red
    assert "DISAGREE" in html[html.index('id="sec-summary"') : html.index('id="sec-traceability"')]
    md = (dossier_dir / "dossier.md").read_text()
    assert "> **⛔ Error:** " in md and "⛔ DISAGREES" in md


def test_agreeing_results_show_no_error():
    r = synthetic_results(runs=300)
    agreeing = dataclasses.replace(r, crosscheck=tuple(dataclasses.replace(c, agrees=True) for c in r.crosscheck))
    sec = _section(render_dossier(agreeing, Path("."), ("html",))["dossier.html"].decode())
    assert "lies outside the simulated rate" not in sec and 'badge error">DISAGREES' not in sec
    assert sec.count('badge pass">agrees') == len(r.crosscheck) == 4


def test_bounds_and_design_quantities_with_their_equations(dossier_dir):
    sec = _section((dossier_dir / "dossier.html").read_text())
    for value in ("121.44 m", "7.8 s", "500 ms", "15 m", "136.44 m", "90 ms", "145.44 m"):
        assert f"<strong>{value}</strong>" in sec, value
    assert "s_stop = v t_r - a t_r^2/6 + (v - a t_r/2)^2/(2a)" in sec and "r_g = s_stop + v t_proc" in sec
    assert "Davare 2007 / Duerr 2019" in sec and "110 ms / 10 ms" in sec  # DET-BUDGET
    assert "&lt; 810 ms" in sec and "given a timely detection" in sec


def test_simulated_range_outside_the_bounds_is_an_error(results):
    budgets = tuple(
        dataclasses.replace(b, summary=dataclasses.replace(b.summary, max=31.0)) if b.id == "TRJ-BUDGET" else b
        for b in results.budgets
    )  # the analysis says exactly 30 ms
    before = {b["id"] for b in analytic_section(results)["outside"]}
    # the synthetic batch is not physical: its warning comes before the sensor model allows
    assert "WRN-BUDGET" in before and "TRJ-BUDGET" not in before
    sec = analytic_section(dataclasses.replace(results, budgets=budgets))
    assert {b["id"] for b in sec["outside"]} == before | {"TRJ-BUDGET"} and sec["headline"]["status"] == "error"
    assert {b["id"]: b["within"] for b in sec["bounds"]}["ECREQ-2"] is None  # conditional basis: not required


def test_without_analytic_results_the_section_says_why(tmp_path):
    plain = synthetic_results(runs=300, analytic=False)
    assert plain.analytic is None and plain.crosscheck == ()
    assert Results.from_json(plain.to_json()) == plain
    html = render_dossier(plain, tmp_path, ("html",))["dossier.html"].decode()
    assert "carry no analytic evaluation" in _section(html)
    data = plain.to_dict()
    del data["analytic"], data["crosscheck"], data["model"]["overrides"]  # a results.json of before
    assert Results.from_dict(data) == plain


def test_uniform_speed_says_why_there_is_no_exact_probability(results):
    model = load_model(
        ROOT / "models" / "aeb_highway_baseline.yaml",
        overrides={"scenario.ego.speed": "{uniform: {min: 25 m/s, max: 35 m/s}}"},
    )
    an = analytic_data(model)
    assert an.exact_note and all(c.probability is None for c in an.constraints)
    html = render_dossier(dataclasses.replace(results, analytic=an, crosscheck=()), Path("."), ("html",))[
        "dossier.html"
    ].decode()
    assert "no exact violation probability for this model: " + an.exact_note in _section(html)
    assert "no exact probability to compare" in html


def test_formatting_helpers():
    assert ms(810_000_000) == "810 ms" and ms(810_000_000, True) == "< 810 ms" and ms(None) == "\u2013"
    bound = next(
        c
        for c in analytic_data(load_model(ROOT / "models" / "aeb_highway_baseline.yaml")).constraints
        if c.min_ns is not None and c.max_ns is None
    )
    assert limit(dataclasses.replace(bound, min_ns=800_000_000)) == "\u2265 800 ms"
    assert quantity_value(DerivedQuantity("t", "t", 0.09, "s", "", "")) == "90 ms"
    assert quantity_value(DerivedQuantity("s", "s", 121.44, "m", "", "")) == "121.44 m"


def test_a_kept_monte_carlo_verdict_that_its_exact_value_contradicts_is_named():
    """The committed 20 Hz dossier: WRN-BUDGET (zero tolerance) passes by the count, 0 of
    10 000 runs, while its exact 4.8e-7 > 0 fails it; the default ``auto`` keeps the Monte
    Carlo's conclusive verdict and the section says so. With ``--method mc`` it does not."""
    results = Results.from_json((ROOT / "reports" / "aeb_highway_20hz" / "results.json").read_text(encoding="utf-8"))
    section = analytic_section(results)
    assert [(o["id"], o["entry"].verdict, o["exact_verdict"]) for o in section["overruled"]] == [
        ("WRN-BUDGET", "pass", "fail")
    ]
    assert not section["decided"]
    md = render_dossier(results, Path("."), ("md",))["dossier.md"].decode()
    assert "WRN-BUDGET: pass by the simulation (0 of 10 000 runs violate, accepted 0 %), while its exact" in md
    assert analytic_section(dataclasses.replace(results, method="mc"))["overruled"] == []
