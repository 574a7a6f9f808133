"""JUnit XML of the verdicts, for CI dashboards (GitLab, Jenkins) that gate on it.

**The JUnit agrees with the exit code.** One ``testcase`` per requirement (ECREQ),
nothing else: a testcase has a ``<failure>`` exactly when its requirement makes
``aebcheck run`` exit non-zero (:func:`aebcheck.analysis.verdicts.compliant`), so
the suite's ``failures`` are the requirements that failed the build, and a
pipeline that marks a build from the JUnit (Jenkins' "unstable", GitLab's test
report) agrees with one that reads the exit code:

* ``fail``: ``<failure type="RequirementViolated">`` (rate and interval in its message);
* ``inconclusive``: ``<failure type="Inconclusive">``, or, with
  ``allow_inconclusive`` (``--allow-inconclusive``, which makes it pass the exit
  code), ``<skipped>``;
* a requirement no run evaluated: ``<failure type="NotEvaluable">`` (its verdict is
  inconclusive: ``<skipped>`` when inconclusive is allowed);
* ``pass``: no child but ``<system-out>``.

The diagnostics that do not decide compliance are the suite's ``<properties>``,
never testcases: each budget (``budget:<id>``, its verdict and message) and each
exact probability of the analytic cross-check (``crosscheck:<id>``, ``agrees``
or ``DISAGREES``), beside seed, runs, the model's path and sha256, the tool, the
``--set`` overrides (``set:<path>``) and whether inconclusive was allowed.

**The test matrix.** For a model with ``test_cases:``, one more testcase per (test
case, requirement), ``classname`` ``<classname>.<case id>``, failed exactly as a
requirement's (a case that does not pass fails the exit code).

**Unique names.** ``classname`` and the suite's ``name`` are the model name, or
``<prefix>.<model name>`` with ``prefix`` (``--junit-prefix``, as pytest's): GitLab
merges test cases with the same classname and name, so two models or two
``--set`` variants of one model in one pipeline need different prefixes.

**Dialect.** The document validates against Jenkins' junit-4 XSD
(``tests/data/junit/jenkins-junit-4.xsd``): no ``testcase@file`` and no
``testsuites@skipped`` (GitLab reads both, but needs neither), ``<skipped>``
with text only. Built with :mod:`xml.etree.ElementTree`, so every text and
attribute is escaped. ``docs/dossier.md``, "junit.xml".
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from typing import Any

from aebcheck.analysis.results import CaseResult, CaseVerdict, CrossCheck, RequirementResult, Results
from aebcheck.analysis.stats import Verdict
from aebcheck.analysis.verdicts import compliant
from aebcheck.report.render import decided, interval, percent
from aebcheck.report.source import typed_results
from aebcheck.report.writers.base import ReportError

#: a ``--junit-prefix``: printable text that XML can carry (no control characters), one line
_PREFIX = re.compile(r"[^\x00-\x1f\x7f-\x9f]{1,200}")


def check_prefix(prefix: str) -> str:
    """``prefix`` if it can name a JUnit suite, else a ReportError (exit 2), before any work."""
    if prefix and not _PREFIX.fullmatch(prefix):
        raise ReportError(f"--junit-prefix {prefix!r}: at most 200 characters and no control characters")
    return prefix


def _message(entry: RequirementResult) -> str:
    if entry.decision is not None:  # another method decided: say which, and what the Monte Carlo says
        limit = percent(entry.max_violation_rate)
        return f"{entry.constraint.formal}: decided by {decided(entry)}; accepted at most {limit}"
    return (
        f"{entry.constraint.formal}: {entry.violations} of {entry.runs} runs violate "
        f"(rate {percent(entry.violation_rate)}, {percent(entry.confidence)} interval "
        f"{interval(entry.interval)}; accepted at most {percent(entry.max_violation_rate)})"
    )


def _failure_type(verdict: Verdict, runs: int) -> str:
    """Why a verdict that does not pass the exit code fails."""
    if runs == 0:
        return "NotEvaluable"
    return "RequirementViolated" if verdict == "fail" else "Inconclusive"


def _judged(
    classname: str, name: str, verdict: Verdict, runs: int, message: str, detail: str, allow_inconclusive: bool
) -> ET.Element:
    """A ``testcase`` with a ``failure`` exactly when ``verdict`` fails the exit code
    (``detail``: the failure's text), ``skipped`` for an allowed inconclusive one, and
    ``message`` as its output."""
    case = ET.Element("testcase", {"classname": classname, "name": name, "time": "0"})
    if not compliant([verdict], allow_inconclusive):
        kind = _failure_type(verdict, runs)
        failure = ET.SubElement(case, "failure", {"message": f"{kind}: {message}", "type": kind})
        failure.text = detail
    elif verdict != "pass":  # inconclusive, allowed
        ET.SubElement(case, "skipped").text = f"inconclusive (allowed): {message}"
    return case


def testcase(entry: RequirementResult, classname: str, allow_inconclusive: bool = False) -> ET.Element:
    """The ``testcase`` of one requirement's verdict: a ``failure`` exactly when the
    verdict fails the exit code, ``skipped`` for an allowed inconclusive one."""
    message = _message(entry) if entry.runs else f"{entry.id} has no evaluated run"
    more = f"; about {entry.runs_to_decide} runs would decide" if entry.runs_to_decide else ""
    detail = f"{entry.id} ({entry.level}): {entry.title}\n{entry.verdict}: {message}{more}"
    case = _judged(classname, entry.id, entry.verdict, entry.runs, message + more, detail, allow_inconclusive)
    ET.SubElement(case, "system-out").text = message
    return case


def case_testcase(case: CaseResult, v: CaseVerdict, classname: str, allow_inconclusive: bool = False) -> ET.Element:
    """The ``testcase`` of one (test case, requirement) cell of the test matrix,
    ``classname`` ``<classname>.<case id>``: a ``failure`` exactly when its verdict fails
    the exit code (the case then fails it), as :func:`testcase`."""
    message = (
        f"{case.id} ({case.scenario}): {v.formal}: {v.violations} of {v.runs} runs violate "
        f"(rate {percent(v.violation_rate)}, {percent(v.confidence)} interval {interval(v.interval)}; "
        f"accepted at most {percent(v.max_violation_rate)})"
    )
    detail = f"{v.requirement} in test case {case.id}: {case.title}\n{v.verdict}: {message}"
    # a case always has runs: a failing cell is violated or inconclusive, never "not evaluable"
    cell = _judged(
        f"{classname}.{case.id}", v.requirement, v.verdict, max(v.runs, 1), message, detail, allow_inconclusive
    )
    ET.SubElement(cell, "system-out").text = message
    return cell


def _crosscheck_text(c: CrossCheck) -> str:
    return (
        f"{'agrees' if c.agrees else 'DISAGREES'}: exact {percent(c.exact)} (error bound {c.error_bound:.1e}) "
        f"vs simulated {c.violations} of {c.runs} = {percent(c.violation_rate)}, "
        f"{percent(c.confidence)} interval {interval(c.interval)}"
    )


def properties(r: Results, allow_inconclusive: bool = False) -> list[tuple[str, str]]:
    """The suite's properties: what reproduces the run, then the diagnostics that do
    not decide compliance (budgets, the analytic cross-check)."""
    props = [
        ("seed", str(r.seed)),
        ("runs", str(r.runs)),
        ("model_sha256", r.model.sha256),
        ("model_path", r.model.path),
        ("tool", f"{r.tool.name} {r.tool.version}"),
        ("allow_inconclusive", "true" if allow_inconclusive else "false"),
        *((("method", r.method + (" --rare" if r.rare else "")),) if r.methods_stated() else ()),
    ]
    props += [(f"set:{path}", value) for path, value in sorted(r.model.overrides.items())]
    props += [(f"budget:{b.id}", f"{b.verdict}: {_message(b)}") for b in r.budgets]
    props += [(f"crosscheck:{c.requirement}", _crosscheck_text(c)) for c in r.crosscheck]
    return props


def suite_name(model_name: str, prefix: str = "") -> str:
    """The suite's name and every testcase's classname: ``<prefix>.<model name>``."""
    return f"{prefix}.{model_name}" if prefix else model_name


def _counts(cases: Iterable[ET.Element]) -> dict[str, str]:
    cases = list(cases)
    return {
        "tests": str(len(cases)),
        "failures": str(sum(c.find("failure") is not None for c in cases)),
        "errors": "0",
    }


def junit_xml(results: Results | Mapping[str, Any], *, prefix: str = "", allow_inconclusive: bool = False) -> bytes:
    """The JUnit document (UTF-8 bytes with XML declaration) of ``results`` (or of
    their ``to_dict()`` data); ``prefix`` and ``allow_inconclusive`` as
    ``--junit-prefix`` and ``--allow-inconclusive`` of ``aebcheck run``."""
    r = typed_results(results)
    name = suite_name(r.model.name or "model", prefix)
    cases = [testcase(e, name, allow_inconclusive) for e in r.requirements]
    cases += [case_testcase(c, v, name, allow_inconclusive) for c in r.test_cases for v in c.requirements]
    counts = _counts(cases)
    skipped = str(sum(c.find("skipped") is not None for c in cases))
    root = ET.Element("testsuites", {"name": f"aebcheck {name}", **counts, "time": "0"})
    suite = ET.SubElement(
        root,
        "testsuite",
        {
            "name": name,
            **counts,
            "skipped": skipped,
            "time": "0",
            "timestamp": r.created.rstrip("Z") or "1970-01-01T00:00:00",
            "hostname": "aebcheck",
            "id": "0",
            "package": name,
        },
    )
    props = ET.SubElement(suite, "properties")
    for key, value in properties(r, allow_inconclusive):
        ET.SubElement(props, "property", {"name": key, "value": value})
    suite.extend(cases)
    ET.indent(root)
    text: bytes = ET.tostring(root, encoding="utf-8", xml_declaration=True)
    return text + b"\n"
