"""The report's boundary: typed results and the model built once from their snapshot;
a snapshot that is not a model is a clear error (exit 2 for aebcheck report)."""

from __future__ import annotations

import copy
import dataclasses
import json

import pytest
from typer.testing import CliRunner

from aebcheck.analysis.results import Results, ResultsError
from aebcheck.cli import app
from aebcheck.model.frozen import thaw
from aebcheck.report.source import Source
from aebcheck.report.write import render_dossier


def test_the_model_is_built_from_the_snapshot_once(results):
    source = Source.of(results)
    assert Source.of(source) is source
    assert thaw(source.model.document) == results.model.document and source.model.origins == results.model.origins
    assert [r.id for r in source.model.requirements][:2] == ["LREQ-1", "LREQ-2"]
    from_data = Source.of(results.to_dict())
    assert from_data.results == results and from_data.model == source.model


def _broken(results, edit) -> dict:
    data = copy.deepcopy(results.to_dict())
    edit(data["model"]["document"])
    return data


def _unknown_component(doc: dict) -> None:
    doc["functions"]["data_acquisition"]["component"] = "nowhere"


def _in_process(results, edit) -> Results:
    """Results made in-process (as by aebcheck run) whose snapshot ``edit`` broke: no
    reader checked it, so building it is what finds the problem."""
    doc = copy.deepcopy(dict(results.model.document))
    edit(doc)
    return dataclasses.replace(results, model=dataclasses.replace(results.model, document=doc))


def test_a_snapshot_that_is_not_a_model_is_a_results_error(results, tmp_path):
    broken = _in_process(results, _unknown_component)
    with pytest.raises(ResultsError) as exc:
        render_dossier(broken, tmp_path)
    ptr, message = exc.value.problems[0]
    assert ptr == "/model/document/functions/data_acquisition/component"
    assert message.startswith("the model snapshot: ") and "'nowhere'" in message
    unit = _in_process(results, lambda doc: doc["vehicle"]["braking"].update(t_response="fast"))
    with pytest.raises(ResultsError, match=r"^/model/document/vehicle/braking/t_response: the model snapshot: "):
        Source.of(unit)
    gone = _in_process(results, lambda doc: doc.pop("scenario"))
    with pytest.raises(ResultsError, match=r"^/model/document: the model snapshot: not a model \(KeyError"):
        Source.of(gone)
    with pytest.raises(ResultsError, match=r"^/model/document/functions/data_acquisition/component: "):
        Source.of(_broken(results, _unknown_component))  # data as to_dict() gives it: the same


def test_aebcheck_report_of_a_snapshot_that_is_not_a_model_exits_2(results, tmp_path):
    src = tmp_path / "results.json"
    src.write_text(json.dumps(_broken(results, _unknown_component)), encoding="utf-8")
    out = tmp_path / "d"
    res = CliRunner().invoke(app, ["report", str(src), "--out", str(out)], env={"COLUMNS": "300"})
    assert res.exit_code == 2, res.output
    assert res.output.startswith(f"error: {src}: /model/document/functions/data_acquisition/component: ")
    assert "Traceback" not in res.output and not out.exists()
