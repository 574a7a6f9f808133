# A small test matrix for the lever tests (sweep, optimize, per-case counterexamples):
# the baseline at 20 m/s with a short guaranteed range (r_g 90 m) and two test cases,
# LOW (20 m/s, the model's own speed) and HIGH (30 m/s). Varying the sensor's maximum
# range r_max: the model's own ECREQs and LOW pass from 110 m on, HIGH fails at 110 m and
# 140 m (it hits the object) and passes from 170 m, so the test case alone decides there.
extends: ../../../models/aeb_highway_baseline.yaml
name: two_cases
scenario: {ego: {speed: 20 m/s}}
functions: {data_acquisition: {params: {r_g: 90 m}}}
requirements:
  ECREQ-2:
    acceptance: {max_violation_rate: 0.2, confidence: 0.95}
  ECREQ-NO-IMPACT:
    level: ECREQ
    title: Impact avoided
    text: No contact with the object.
    derives_from: [TREQ-1]
    constraint: {kind: outcome, of: impact_speed, max: 0 km/h}
    acceptance: {max_violation_rate: 0.05, confidence: 0.95}
test_cases:
  LOW:
    title: Stationary object, 20 m/s
    paragraphs: [UN-R131 5.2.2]
    scenario: {ego: {speed: 20 m/s}}
    requirements: [ECREQ-NO-IMPACT]
  HIGH:
    title: Stationary object, 30 m/s
    paragraphs: [UN-R131 5.2.2]
    scenario: {ego: {speed: 30 m/s}}
    requirements: [ECREQ-NO-IMPACT, ECREQ-2]
simulation: {runs: 200}
