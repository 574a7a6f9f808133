"""The loaded model is frozen all the way down, indexed once, and still pickles."""

from __future__ import annotations

import copy
import dataclasses
import pickle
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import pytest

from aebcheck.model import load_model
from aebcheck.model import types as t
from aebcheck.model.frozen import FrozenMap, freeze, thaw

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"


@pytest.fixture(scope="module")
def baseline() -> t.Model:
    return load_model(BASELINE)


# --- FrozenMap ----------------------------------------------------------------------------


def test_a_frozen_map_cannot_be_changed_and_copies_what_it_is_given():
    source = {"a": 1, "b": 2}
    m = FrozenMap(source)
    source["a"] = 99  # the caller's dict is not the map's
    assert m["a"] == 1 and list(m) == ["a", "b"] and len(m) == 2 and "b" in m and m.get("z") is None
    with pytest.raises(TypeError):
        m["a"] = 3  # type: ignore[index]
    with pytest.raises(TypeError):
        del m["a"]  # type: ignore[attr-defined]
    with pytest.raises(AttributeError):
        m.update({"c": 3})  # type: ignore[attr-defined]
    with pytest.raises(AttributeError):
        m._items = {}  # type: ignore[misc]


def test_a_frozen_map_equals_a_mapping_with_its_items_and_hashes_by_them():
    assert FrozenMap({"a": 1}) == {"a": 1} and FrozenMap({"a": 1}) == {"a": 1}
    assert FrozenMap({"a": 1}) != {"a": 2} and FrozenMap({"a": 1}) != [("a", 1)]
    assert hash(FrozenMap({"a": 1, "b": (1, 2)})) == hash(FrozenMap({"b": (1, 2), "a": 1}))
    assert len({FrozenMap({"a": 1}), FrozenMap({"a": 1})}) == 1


def test_a_frozen_map_pickles_and_copies():
    m = FrozenMap({"a": 1, "nested": FrozenMap({"b": (1.5, 2.5)})})
    for other in (pickle.loads(pickle.dumps(m)), copy.copy(m), copy.deepcopy(m)):
        assert type(other) is FrozenMap and other == m and type(other["nested"]) is FrozenMap


def test_freeze_and_thaw_round_trip_plain_data():
    doc = {"a": [1, {"b": [2, 3]}], "c": {"d": "x"}, "e": None}
    frozen = freeze(doc)
    assert isinstance(frozen, FrozenMap) and frozen["a"] == (1, FrozenMap({"b": (2, 3)}))
    assert thaw(frozen) == doc and type(thaw(frozen)["a"]) is list


# --- the model ----------------------------------------------------------------------------


def test_the_parameters_of_a_function_are_read_only(baseline):
    params = baseline.function("data_acquisition").params
    with pytest.raises(TypeError):
        params["r_g"] = 1.0  # type: ignore[index]
    assert params["r_g"] == pytest.approx(136.44)


def test_every_mapping_and_sequence_of_the_model_is_immutable(baseline):
    assert isinstance(baseline.document, FrozenMap) and isinstance(baseline.origins, FrozenMap)
    with pytest.raises(TypeError):
        baseline.document["functions"]["data_acquisition"]["params"]["r_g"] = "1 m"  # type: ignore[index]
    assert isinstance(baseline.document["requirements"]["ECREQ-2"]["derives_from"], tuple)
    with pytest.raises(TypeError):
        baseline.origins["/name"] = "elsewhere"  # type: ignore[index]
    with pytest.raises(dataclasses.FrozenInstanceError):
        baseline.function("data_acquisition").params = {}  # type: ignore[misc]


def test_lists_and_dicts_given_to_the_constructors_become_tuples_and_frozen_maps():
    f = t.Function(
        id="f",
        title="f",
        component="c",
        behavior="b",
        params={"x": [1, 2]},
        activation=t.Triggered(),
        execution=t.Fixed(0),
        inputs=["g"],
    )  # type: ignore[arg-type]
    assert f.inputs == ("g",) and f.params == {"x": (1, 2)} and isinstance(f.params, FrozenMap)
    step = t.Step(id="s", chain="c", description="", depends_on=["r"])  # type: ignore[arg-type]
    chain = t.EventChain(id="c", title="c", view="white-box", steps=[step], realizes=[["a", "s"]])  # type: ignore[arg-type]
    assert step.depends_on == ("r",) and chain.steps == (step,) and chain.realizes == (("a", "s"),)
    assert hash(f) == hash(dataclasses.replace(f))  # hashable now that nothing in it is mutable


def test_wide_dataclasses_are_constructed_by_keyword():
    with pytest.raises(TypeError):
        t.Step("s", "c", "")  # type: ignore[misc]
    with pytest.raises(TypeError):
        t.Function("f", "f", "c", "b", {}, t.Triggered(), t.Fixed(0))  # type: ignore[misc]
    with pytest.raises(TypeError):
        t.LatencyConstraint("a", "b", 1, 2)  # type: ignore[misc]


def test_an_unknown_id_is_a_key_error_with_a_did_you_mean(baseline):
    for lookup, wrong, right in (
        (baseline.function, "data_acquisiton", "data_acquisition"),
        (baseline.step, "warnd", "warned"),
        (baseline.requirement, "ECREQ-22", "ECREQ-2"),
        (baseline.chain, "ec_white", "ec_white_box"),
        (baseline.component, "radr", "radar"),
    ):
        assert lookup(right).id == right
        with pytest.raises(KeyError) as info:
            lookup(wrong)
        assert isinstance(info.value, t.UnknownId)
        assert str(info.value).endswith(f"did you mean {right!r}?"), str(info.value)
        assert repr(wrong) in str(info.value) and repr(baseline.name) in str(info.value)


def test_the_index_is_built_once_with_the_model(baseline):
    index = baseline.index
    assert baseline.steps is baseline.steps and baseline.index is index  # stored, not recomputed
    assert baseline.step("warned") is index.steps["warned"]
    assert baseline.realization("t1") == "warned" and baseline.realization("warned") == "warned"
    first = baseline.links[0]
    assert baseline.link_between(first.source, first.target) is first
    assert baseline.link_between(first.target, "nowhere") is None
    assert baseline.paragraphs and baseline.paragraph(baseline.paragraphs[0].id) is baseline.paragraphs[0]


def test_replace_rebuilds_the_index(baseline):
    renamed = tuple(dataclasses.replace(f, id=f"{f.id}_2") for f in baseline.functions)
    other = dataclasses.replace(baseline, functions=renamed)
    assert other.function("data_acquisition_2").id == "data_acquisition_2"
    with pytest.raises(t.UnknownId):
        other.function("data_acquisition")
    assert baseline.function("data_acquisition").id == "data_acquisition"


def test_the_model_pickles_with_its_index(baseline):
    again = pickle.loads(pickle.dumps(baseline))
    assert again == baseline and again.document == baseline.document
    assert again.function("data_acquisition").params == baseline.function("data_acquisition").params
    assert isinstance(again.function("data_acquisition").params, FrozenMap)
    warned = again.step("warned")
    assert any(s is warned for s in again.chain(warned.chain).steps)  # the index shares the model's objects


def _lead_of(model: t.Model) -> tuple[float, str]:
    return model.function("data_acquisition").params["r_g"], model.step("warned").chain  # type: ignore[return-value]


def test_a_worker_process_receives_the_frozen_model(baseline):
    with ProcessPoolExecutor(1) as pool:
        assert pool.submit(_lead_of, baseline).result() == _lead_of(baseline)


def test_a_model_builds_again_from_its_own_frozen_document(variant):
    from aebcheck.model import model_from_document

    # nested mappings in the document (a uniform latency) are FrozenMaps in the model
    _, _, model, problems = variant("latency: 0 ms}", "latency: {uniform: {min: 1 ms, max: 2 ms}}}")
    assert not problems and model.links[0].latency == t.UniformTime(1_000_000, 2_000_000)
    again = model_from_document(model.document, source=model.source, origins=model.origins)
    assert again == dataclasses.replace(model, sources=()) and again.sha256 == model.sha256
