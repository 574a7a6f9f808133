"""Ids and the model name as the dossier uses them: names that would leave
reports/, ids too long for a file name, and ids that would share a slug are
errors at their line."""

from __future__ import annotations

import pytest

from aebcheck.model.names import ID_MAX, slug, slug_collisions
from aebcheck.report.ids import figure_file


def line_of(text: str, needle: str) -> int:
    return text[: text.index(needle)].count("\n") + 1


ACQ = "  ACQ-BUDGET:\n    level: budget\n"


def test_slug():
    assert slug("ECREQ-1.1") == "ecreq-1-1" and slug("UN-R131 5.2.1") == "un-r131-5-2-1"
    assert slug("x/../../tmp/PWNED") == "x-tmp-pwned" and slug("..") == "x"


@pytest.mark.parametrize("name", ['".."', '"."', ".hidden", '""'])
def test_a_model_name_that_is_no_directory_name_is_an_error(variant, name):
    _path, text, model, problems = variant("name: aeb_highway_baseline", f"name: {name}")
    assert model is None and len(problems) == 1
    p = problems[0]
    assert (p.line, p.pointer) == (line_of(text, f"name: {name}"), "/name")
    assert "must start with a letter or digit" in p.message and "names the dossier's directory" in p.message


@pytest.mark.parametrize("name", [".", ".."])
def test_a_name_set_on_the_command_line_is_checked_too(variant, name):
    _, _, model, problems = variant(overrides={"name": name})
    assert model is None and "must start with a letter or digit" in problems[0].message
    assert f"--set name={name}" in str(problems[0])


def test_an_id_longer_than_the_limit_is_an_error_at_its_line(variant):
    long = "L" * 240
    _path, text, model, problems = variant(ACQ, f"  {long}:\n    level: budget\n")
    assert model is None
    mine = [p for p in problems if p.pointer == f"/requirements/{long}"]
    assert mine and mine[0].line == line_of(text, long)
    assert f"has 240 characters, more than the {ID_MAX} allowed" in mine[0].message


def test_the_longest_valid_id_gives_file_names_the_file_system_holds(variant):
    longest = "R" * ID_MAX
    _, _, model, problems = variant("  ACQ-BUDGET:", f"  {longest}:", "[ACQ-BUDGET]", f"[{longest}]")
    assert problems == [] and model is not None
    name = figure_file(f"req-{slug(longest)}-counterexample").split("/")[1]
    assert len(name.encode()) <= 255 and longest.lower() in name  # kept whole, not cut


def test_two_ids_with_one_slug_are_an_error_at_the_second(variant):
    extra = (
        "  acq budget:\n    level: budget\n    text: again.\n    derives_from: [WRN-BUDGET]\n"
        "    constraint: {kind: latency, from: in_range, to: acquired, max: 450 ms}\n"
    )
    _path, text, model, problems = variant("  DET-BUDGET:\n", extra + "  DET-BUDGET:\n")
    assert model is None and len(problems) == 1
    p = problems[0]
    assert (p.line, p.col, p.pointer) == (line_of(text, "acq budget:"), 3, "/requirements/acq budget")
    assert "requirement id 'acq budget' differs from requirement 'ACQ-BUDGET' only in case or punctuation" in p.message


def test_collisions_are_per_kind_and_steps_share_one_kind():
    doc = {
        "requirements": {"t0": {}},
        "chains": {"a": {"steps": {"T0": {}}}, "b": {"steps": {"t0": {}, "t 1": {}, "T-1": {}}}},
        "functions": {"A": {}},
    }
    assert [ptr for ptr, _ in slug_collisions(doc)] == ["/chains/b/steps/t0", "/chains/b/steps/T-1"]
    assert slug_collisions({"requirements": "junk", "chains": {"c": None}}) == []  # robust to bad results data
