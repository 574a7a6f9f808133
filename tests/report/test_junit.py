"""JUnit XML: one testcase per requirement and budget, GitLab/Jenkins attributes."""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET

from aebcheck.report.junit import junit_xml


def test_counts_cases_and_properties(results):
    data = results.to_dict()
    root = ET.fromstring(junit_xml(data))
    assert root.tag == "testsuites"
    suite, _ = root.findall("testsuite")  # the requirements, then the analytic cross-check
    cases = suite.findall("testcase")
    entries = data["requirements"] + data["budgets"]
    assert [c.get("name") for c in cases] == [e["id"] for e in entries]
    assert {c.get("classname") for c in cases} == {"aeb_highway_baseline"}
    fails = [e for e in entries if e["verdict"] == "fail"]
    skipped = [e for e in entries if e["verdict"] == "inconclusive"]
    assert fails and skipped  # the synthetic batch exercises both
    assert suite.get("tests") == str(len(entries)) and suite.get("failures") == str(len(fails))
    assert suite.get("skipped") == str(len(skipped)) and suite.get("errors") == "0" and suite.get("time") == "0"
    checks = data["crosscheck"]
    assert root.get("tests") == str(len(entries) + len(checks)) and root.get("failures") == str(len(fails))
    assert root.get("errors") == str(sum(not c["agrees"] for c in checks))
    by_name = {c.get("name"): c for c in cases}
    acq = by_name["ACQ-BUDGET"].find("failure")
    entry = next(e for e in entries if e["id"] == "ACQ-BUDGET")
    assert f"{entry['violations']} of {entry['runs']} runs" in acq.get("message") and "interval [" in acq.get("message")
    assert by_name["ECREQ-2"].find("skipped") is not None
    assert by_name["ECREQ-1.1"].find("failure") is None and by_name["ECREQ-1.1"].find("skipped") is None
    props = {p.get("name"): p.get("value") for p in suite.find("properties")}
    assert props["seed"] == str(data["seed"]) and props["runs"] == str(data["runs"])
    assert props["model_sha256"] == data["model"]["sha256"]


def test_not_evaluable_is_an_error_and_text_is_escaped(results):
    data = copy.deepcopy(results.to_dict())
    data["requirements"][0]["runs"] = 0
    data["model"]["name"] = 'm<"&>'
    raw = junit_xml(data)
    root = ET.fromstring(raw)
    suite = root.find("testsuite")
    assert suite.get("errors") == "1" and suite.get("name") == 'm<"&>'
    assert suite.find("testcase").find("error") is not None
    assert b'm&lt;"&amp;&gt;' in raw or b"m&lt;&quot;&amp;&gt;" in raw


def test_crosscheck_suite_has_a_case_per_exact_probability_and_disagreement_is_an_error(results):
    data = results.to_dict()
    checks = data["crosscheck"]
    assert any(c["agrees"] for c in checks) and any(not c["agrees"] for c in checks)  # the synthetic batch
    _, suite = ET.fromstring(junit_xml(data)).findall("testsuite")
    assert suite.get("name") == "aeb_highway_baseline analytic cross-check"
    cases = suite.findall("testcase")
    assert [c.get("name") for c in cases] == [c["requirement"] for c in checks]
    for case, check in zip(cases, checks, strict=True):
        error = case.find("error")
        assert (error is None) == check["agrees"]
        if error is not None:
            assert error.get("type") == "CrossCheckDisagreement" and f"of {check['runs']}" in error.get("message")
    assert suite.get("errors") == str(sum(not c["agrees"] for c in checks)) and suite.get("tests") == str(len(checks))


def test_without_analytic_there_is_one_suite(results):
    data = copy.deepcopy(results.to_dict())
    data["crosscheck"] = []
    root = ET.fromstring(junit_xml(data))
    assert len(root.findall("testsuite")) == 1 and root.get("errors") == "0"
