"""Semantic checks: each with a failing example, its message and its line."""

import pytest

WB_RANGE = "      in_range:\n        description: The object is at r_max, the sensor's maximum range.\n"


@pytest.mark.parametrize(
    "old, new, needle, message",
    [
        # references
        (
            "t1: {description: The driver warning is issued., depends_on: [t0]}",
            "t1: {description: The driver warning is issued., depends_on: [t00]}",
            "t00",
            "step 't1' depends on 't00', which is not a step of chain 'ec_black_box'; did you mean 't0'?",
        ),
        (
            "{function: data_acquisition, event: detection}",
            "{function: data_acquisition, event: detektion}",
            "detektion",
            "function 'data_acquisition' (behavior sensor.truncated_exponential) has no event 'detektion'",
        ),
        (
            "{function: object_detection, event: object}",
            "{function: object_detector, event: object}",
            "object_detector",
            "observes unknown function 'object_detector'; did you mean 'object_detection'?",
        ),
        ("component: brake_ecu", "component: brake_ecux", "brake_ecux", "runs on unknown component 'brake_ecux'"),
        (
            "inputs: [object_detection]",
            "inputs: [object_detect]",
            "object_detect]",
            "reads unknown function 'object_detect'; did you mean 'object_detection'?",
        ),
        (
            "{from: radar, to: adas_ecu, latency: 0 ms}",
            "{from: radar, to: adas, latency: 0 ms}",
            "to: adas,",
            "link 'radar_to_adas' to unknown component 'adas'; did you mean 'adas_ecu'?",
        ),
        (
            "derives_from: [TREQ-2]",
            "derives_from: [TREQ-3]",
            "TREQ-3",
            "ECREQ-2 derives from 'TREQ-3', which is neither a requirement nor a paragraph",
        ),
        (
            "{kind: latency, from: acquired, to: detected, max: 10 ms}",
            "{kind: latency, from: acquired, to: detectd, max: 10 ms}",
            "detectd",
            "DET-BUDGET constrains unknown step 'detectd'; did you mean 'detected'?",
        ),
        # cycles
        (
            "t0: {description: An obstacle enters the sensor's detection range.}",
            "t0: {description: An obstacle enters the sensor's detection range., depends_on: [t4]}",
            "t0: {",
            "causal dependency cycle in chain 'ec_black_box': t0 -> t4 -> t3 -> t2 -> t0",
        ),
        (
            "derives_from: [ACQ-BUDGET]",
            "derives_from: [ACQ-BUDGET, WRN-BUDGET]\n    rationale: x",
            "derives_from: [ACQ",
            None,
        ),  # a budget may derive from several budgets: no error (checked below)
        (
            "inputs: [collision_assessment]",
            "inputs: [collision_assessment, brake_control]",
            "collision_assessment, brake",
            "data-flow cycle in function inputs: brake_control -> brake_control",
        ),
        # start step and refinement
        (
            "t3: {description: The vehicle decelerates with at least a_const., depends_on: [t2]}",
            "t3: {description: The vehicle decelerates with at least a_const.}",
            "t3: {",
            "chain 'ec_black_box' has more than one start step (t0, t3); only 't0' may have no depends_on",
        ),
        (
            "t3: full_deceleration, t4: standstill}",
            "t3: full_deceleration}",
            "realizes:",
            "the refinement of 'ec_black_box' does not realize black-box step(s) t4",
        ),
        (
            "refines: ec_black_box",
            "refines: ec_white_box",
            "refines: ec_white_box",
            "chain 'ec_white_box' refines 'ec_white_box', which is not a black-box chain",
        ),
        ("t0: in_range,", "t9: in_range,", "t9: in_range", "'t9' is not a step of the refined chain 'ec_black_box'"),
        (
            "        observes: {scenario: object_in_range}\n",
            "",
            "      in_range:",
            "white-box step 'in_range' needs 'observes'",
        ),
        # ontology
        (
            "derives_from: [TREQ-2]",
            "derives_from: [LREQ-2]",
            "[LREQ-2]\n    constraint: {kind: latency, from: t1",
            "ECREQ-2 (ECREQ) derives from 'LREQ-2' (LREQ); an ECREQ derives from a TREQ",
        ),
        (
            "derives_from: [UN-R131 5.2.2]",
            "derives_from: [TREQ-1]",
            "[TREQ-1]\n  LREQ-2",
            "LREQ-1 (LREQ) derives from 'TREQ-1' (TREQ); an LREQ derives from a regulation paragraph",
        ),
        (
            "    constraint: {kind: latency, from: assessing, to: brake_requested, max: 10 ms}\n",
            "",
            "  COL-BUDGET:",
            "COL-BUDGET (budget) needs a 'constraint' on event-chain steps",
        ),
        (
            "derives_from: [LREQ-1]",
            "derives_from: [LREQ-1]\n    constraint: {kind: latency, from: t0, to: t1, max: 1 s}",
            "constraint: {kind: latency, from: t0",
            "TREQ-1 (TREQ) cannot carry a constraint",
        ),
        (
            "{kind: latency, from: in_range, to: warned, max: 800 ms}",
            "{kind: latency, from: t0, to: t1, max: 800 ms}",
            "from: t0, to: t1, max: 800",
            "budget WRN-BUDGET constrains 't0', a black-box step",
        ),
        (
            "{kind: latency, from: t1, to: t2, min: 800 ms}",
            "{kind: latency, from: t1, to: t2}",
            "from: t1, to: t2}",
            "ECREQ-2: a latency constraint needs 'min', 'max' or both",
        ),
        (
            "{kind: latency, from: t1, to: t2, min: 800 ms}",
            "{kind: latency, from: t1, to: t2, min: 800 ms, max: 1 ms}",
            "from: t1, to: t2, min: 800 ms, max",
            "ECREQ-2: min is greater than max",
        ),
        (
            "{kind: latency, from: t1, to: t2, min: 800 ms}",
            "{kind: latency, from: t1, to: t1, min: 800 ms}",
            "to: t1, min",
            "ECREQ-2: 'from' and 'to' are the same step 't1'",
        ),
        # values
        (
            "{r_g: 136.44 m, r_max: 160.44 m}",
            "{r_g: 170 m, r_max: 160.44 m}",
            "r_g: 170 m",
            "r_g (170 m) must be less than r_max (160.44 m)",
        ),
        (
            "{r_g: 136.44 m, r_max: 160.44 m}",
            "{r_g: -1 m, r_max: 160.44 m}",
            "r_g: -1 m",
            "r_g must lie in [0 m, 10000 m], got -1 m",
        ),  # a declared range; the behavior's own check then waits
        ("{horizon: 90 ms}", "{horizon: -10 ms}", "horizon: -10 ms", "horizon must lie in [0 ns, 3600 s], got -10 ms"),
        (
            "ego: {speed: 30 m/s}",
            "ego: {speed: {uniform: {min: 30 m/s, max: 20 m/s}}}",
            "min: 30 m/s",
            "uniform min is greater than max",
        ),
        ("ego: {speed: 30 m/s}", "ego: {speed: 0 m/s}", "speed: 0 m/s", "ego speed must be greater than 0 m/s"),
        (
            "ego: {speed: 30 m/s}",
            "ego: {speed: {choice: {values: [20 m/s, 30 m/s], weights: [1]}}}",
            "weights",
            "1 weights for 2 values",
        ),
        (
            "{frequency: 25 Hz, phase: random}",
            "{frequency: 25 Hz, phase: 40 ms}",
            "phase: 40 ms",
            "phase of 'trajectory_prediction' must lie in [0, period) = [0, 40 ms)",
        ),
        (
            "execution: 10 ms\n    inputs: [data_acquisition]",
            "execution: -1 ms\n    inputs: [data_acquisition]",
            "execution: -1 ms",
            "execution time must not be negative",
        ),
        (
            "activation: triggered\n    execution: 10 ms\n    inputs: [data_acquisition]",
            "activation: triggered\n    execution: 10 ms",
            "activation: triggered",
            "function 'object_detection' is triggered but has no inputs",
        ),
        (
            "adas_to_brake: {from: adas_ecu, to: brake_ecu, latency: 0 ms}",
            "",
            "[collision_assessment]",
            "function 'brake_control' on 'brake_ecu' reads 'collision_assessment' on 'adas_ecu', but no link",
        ),
    ],
)
def test_semantic_error(variant, old, new, needle, message):
    path, text, model, problems = variant(old, new)
    if message is None:
        assert model is not None, [str(p) for p in problems]
        return
    assert model is None
    matching = [p for p in problems if message in p.message]
    assert matching, [str(p) for p in problems]
    assert matching[0].path == path
    assert matching[0].line == text[: text.index(needle)].count("\n") + 1, str(matching[0])


def test_derives_from_cycle_is_printed(variant):
    _, _text, model, problems = variant(
        "derives_from: [WRN-BUDGET]\n    constraint: {kind: latency, from: in_range, to: acquired",
        "derives_from: [DET-ERROR-RATE]\n    constraint: {kind: latency, from: in_range, to: acquired",
    )
    assert model is None
    assert any("derives_from cycle: ACQ-BUDGET -> DET-ERROR-RATE -> ACQ-BUDGET" in p.message for p in problems)


def test_duplicate_step_ids_across_chains(variant):
    _, _, _model, problems = variant("      in_range:\n", "      t0:\n", "t0: in_range", "t0: t0")
    assert any("step id 't0' is also a step of chain 'ec_black_box'" in p.message for p in problems)
