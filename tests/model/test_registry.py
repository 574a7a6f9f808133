"""The registry of behaviors: built-ins, plugins found through entry points,
unknown names with a did-you-mean, and what the model layer checks with the
declarations (input kinds per slot, triggering inputs)."""

from __future__ import annotations

import textwrap
import warnings
from importlib import metadata
from pathlib import Path

import pytest

from aebcheck.behaviors import Behavior, Declaration, Event, Forward, Input, Timing
from aebcheck.model import check_model, registry, schemadef

BASELINE = Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml"


class _Echo(Behavior):
    def job(self, t):
        return t


ECHO = Declaration(
    "test.echo",
    "echoes",
    (),
    (Input("detection"), Input("track", triggers=False)),
    "detection",
    (Event("echo", "every job", Timing.DATA),),
    Forward(),
    _Echo,
)


def test_built_ins_in_order_and_unknown_names_suggest_the_closest():
    reg = registry.discover(())
    assert list(reg) == [d.name for d in registry.BUILTINS] and reg.skipped == ()
    assert str(reg.origin("detection.forward")) == "built-in"
    with pytest.raises(KeyError) as info:  # a KeyError, so Mapping.get still answers None
        reg["detection.forwrd"]
    assert isinstance(info.value, registry.UnknownBehavior)
    assert str(info.value) == "unknown behavior 'detection.forwrd'; did you mean 'detection.forward'?"
    assert reg.get("nothing.like.it") is None


def test_broken_plugins_are_skipped_with_a_message_naming_them(tmp_path, monkeypatch):
    (tmp_path / "aebcheck_test_plugins.py").write_text(
        textwrap.dedent("""
        from aebcheck.behaviors import Behavior, Declaration, Event, Forward, Timing
        NOT_ONE = 42
        def contradicts():
            return Declaration("test.twice", "", (), (), "x", (Event("e", "", Timing.DATA),) * 2, Forward(), Behavior)
    """),
        encoding="utf-8",
    )
    (tmp_path / "aebcheck_test_contradiction.py").write_text(
        "from aebcheck_test_plugins import contradicts\nDECLARATION = contradicts()\n", encoding="utf-8"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    group = registry.GROUP
    reg = registry.discover(
        [
            metadata.EntryPoint("test.number", "aebcheck_test_plugins:NOT_ONE", group),
            metadata.EntryPoint("test.twice", "aebcheck_test_contradiction:DECLARATION", group),
            metadata.EntryPoint("test.missing", "aebcheck_test_plugins:NO_SUCH_NAME", group),
        ]
    )
    assert list(reg) == [d.name for d in registry.BUILTINS]
    assert reg.skipped == (
        "behavior plugin 'test.missing' (aebcheck_test_plugins:NO_SUCH_NAME) cannot be loaded: AttributeError: "
        "module 'aebcheck_test_plugins' has no attribute 'NO_SUCH_NAME'",
        "behavior plugin 'test.number' (aebcheck_test_plugins:NOT_ONE) does not name an aebcheck.behaviors."
        "Declaration (it is a int)",
        "behavior plugin 'test.twice' (aebcheck_test_contradiction:DECLARATION) cannot be loaded: DeclarationError: "
        "behavior 'test.twice': event names repeat",
    )


def test_current_warns_once_per_skipped_plugin(monkeypatch):
    monkeypatch.setattr(
        registry.metadata,
        "entry_points",
        lambda group: [metadata.EntryPoint("test.gone", "aebcheck_no_such_plugin:X", group)],
    )
    registry.use(None)
    try:
        with pytest.warns(registry.PluginWarning, match="behavior plugin 'test.gone'"):
            reg = registry.current()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert registry.current() is reg  # built once
    finally:
        registry.use(None)


def test_two_plugins_of_one_name_clash():
    with pytest.raises(
        registry.PluginError,
        match="behavior 'test.echo' of plugin registered in-process is already "
        r"registered \(plugin registered in-process\)",
    ):
        registry.discover(()).extended(ECHO, ECHO)


def test_the_schema_follows_the_registry():
    with registry.registered(ECHO) as reg:
        schema = schemadef.model_schema(reg)
        fn = schema["definitions"]["complete"]["properties"]["functions"]["additionalProperties"]
        assert fn["properties"]["behavior"]["enum"][-1] == "test.echo"
        assert fn["allOf"][-1]["if"]["properties"]["behavior"] == {"const": "test.echo"}
    assert (
        "test.echo"
        not in schemadef.model_schema()["definitions"]["complete"]["properties"]["functions"]["additionalProperties"][
            "properties"
        ]["behavior"]["enum"]
    )


def _with_echo(variant, inputs: str):
    """The baseline with one more function, ``echo`` (behavior test.echo) on the ADAS ECU."""
    return variant(
        "\nscenario:\n",
        f"""
  echo:
    component: adas_ecu
    behavior: test.echo
    activation: triggered
    inputs: {inputs}

scenario:
""",
    )


def test_each_input_slot_has_its_kind_and_an_input_may_not_trigger(variant):
    with registry.registered(ECHO):
        _, _, model, problems = _with_echo(variant, "[object_detection, trajectory_prediction]")
        assert model is not None, [str(p) for p in problems]
        _, _, model, problems = _with_echo(variant, "[trajectory_prediction, object_detection]")
    assert [p.message for p in problems] == [
        "function 'echo' (behavior test.echo) reads a detection, but 'trajectory_prediction' (behavior "
        "prediction.constant_speed) outputs a track",
        "function 'echo' (behavior test.echo) reads a track, but 'object_detection' (behavior detection.forward) "
        "outputs a detection",
    ]


def test_a_triggered_function_needs_an_input_that_triggers_it(variant):
    quiet = Declaration(
        "test.quiet",
        "never triggered",
        (),
        (Input("detection", triggers=False),),
        "detection",
        (Event("object", "", Timing.DATA),),
        Forward(),
        type("Quiet", (_Echo,), {}),
    )
    with registry.registered(quiet):
        _, _, model, problems = variant("behavior: detection.forward", "behavior: test.quiet")
    assert model is None
    assert [p.message for p in problems] == [
        "function 'object_detection' is triggered, but none of its behavior's inputs triggers it, so it never runs"
    ]


def test_a_plugin_clash_is_a_problem_of_the_model_not_a_traceback(monkeypatch):
    monkeypatch.setattr(
        registry.metadata,
        "entry_points",
        lambda group: [
            metadata.EntryPoint("detection.forward", "aebcheck.behaviors.forward_detection:DECLARATION", group)
        ],
    )
    registry.use(None)
    try:
        model, problems = check_model(BASELINE)
    finally:
        registry.use(None)
    assert model is None and len(problems) == 1 and "is already registered (built-in)" in problems[0].message


def test_a_failing_check_of_a_plugin_is_reported_with_its_name(variant):
    def check(params):
        raise ZeroDivisionError("division by zero")

    broken = Declaration(
        "test.fragile",
        "",
        (),
        (Input("detection"),),
        "detection",
        (Event("object", "", Timing.DATA),),
        Forward(),
        type("Fragile", (_Echo,), {}),
        check,
    )
    with registry.registered(broken):
        _, _, model, problems = variant("behavior: detection.forward", "behavior: test.fragile")
    assert model is None
    assert [p.message for p in problems] == [
        "the checks of behavior test.fragile (plugin registered in-process) failed: ZeroDivisionError: division by zero"
    ]


def test_an_input_that_does_not_trigger_may_not_cross_a_latent_link(variant):
    # echo on the ADAS ECU reads the radar's object detection (triggers) and the prediction (does not)
    with registry.registered(ECHO):
        _, _, _model, problems = variant(
            "\nscenario:\n",
            "\n  echo:\n    component: brake_ecu\n    behavior: test.echo\n"
            "    activation: triggered\n    inputs: [object_detection, trajectory_prediction]\n\nscenario:\n",
            "radar_to_adas: {from: radar, to: adas_ecu, latency: 0 ms}",
            "radar_to_adas: {from: radar, to: adas_ecu, latency: 0 ms}\n  radar_to_brake: {from: radar, to: brake_ecu, "
            "latency: 1 ms}",
            "adas_to_brake: {from: adas_ecu, to: brake_ecu, latency: 0 ms}",
            "adas_to_brake: {from: adas_ecu, to: brake_ecu, latency: 2 ms}",
        )
    assert [p.message for p in problems] == [
        "function 'echo' reads 'trajectory_prediction' through an input that does not trigger it, over a link with "
        "latency ('adas_ecu' -> 'brake_ecu'): the engine supports such an input only on one component or over a "
        "link without latency"
    ]
