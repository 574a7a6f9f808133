"""Markdown injection: every model or results text in dossier.md and sweep.md shows as
that text, parsed by a CommonMark parser (markdown-it-py), and can open no block,
link, image, emphasis or raw HTML; command lines stay inside their code fence."""

from __future__ import annotations

import copy
import re

import pytest
from markdown_it import MarkdownIt

from aebcheck.report import sweep as sweep_report
from aebcheck.report.render import environment, md_code_block, md_escape
from aebcheck.report.write import render_dossier

from synthetic import synthetic_results

#: texts that try every Markdown construct; several open a block when they start a line
HOSTILE = (
    "x\n```\n<img src=x onerror=alert(1)>\n",
    "# heading <script>alert(1)</script>",
    "- item | cell | *bold* _em_ ~~del~~",
    "1. first [link](javascript:alert(1)) ![i](x.svg)",
    "---",
    "> quote &amp; &#60;b&#62; <b>bold</b>",
    "+ plus `code` ``two`` \\ back\\slash\\",
    "===",
    "<div>\nblock\n</div>",
    "[ref]: http://evil.example",
    "    indented $x^2$ <http://evil.example>",
    "2) second\r\nline\u2028sep",
    "## ",
    "-",
)
#: every inline construct at once (the '|' last: a table drops the cells after a split one),
#: appended to each of the above where a text is one of many
INLINE = " *b* _e_ `c` [l](http://x.example) <b>h</b> ![i](y.svg) &amp; ~~s~~ \\ | cell"
#: the raw HTML the templates themselves write: anchors and <code>
OWN_HTML = re.compile(r'\s*(<a id="[a-z0-9-]+">|</a>|<a id="[a-z0-9-]+"></a>|</?code>)\s*')


def parser() -> MarkdownIt:
    return MarkdownIt("commonmark").enable("table")


def tokens(text: str) -> list:
    out = []

    def walk(ts):
        for t in ts:
            out.append(t)
            walk(t.children or [])

    walk(parser().parse(text))
    return out


def folded(text: str) -> str:
    return " ".join(text.split())


def shape(ts) -> list:
    """The document's structure without its texts: what a text must not change."""
    return [
        (t.type, t.tag, t.markup, t.info, t.content if t.type.startswith("html") else None)
        for t in ts
        if t.type not in ("text", "inline", "fence")
    ]


def texts(ts) -> list[str]:
    return [t.content for t in ts if t.type == "text"]


def render_macro(call: str, value: str) -> str:
    env = environment("md")
    return env.from_string('{% import "md/fmt.j2" as fmt %}' + call).render(v=value)


MACROS = (
    "{{ fmt.para(v) }}",
    "{{ fmt.heading(3, v) }}",
    "{{ fmt.note(v) }}",
    "{{ fmt.strong(v) }}",
    "{{ fmt.link(v, 'req-x') }}",
    "{{ fmt.code(v) }}",
    "{{ fmt.badge('pass', v) }}",
    "{{ fmt.error(v) }}",
    "{{ fmt.table(['Head', v], [[v, 'x'], ['y', v]]) }}",
    "{{ fmt.dl([(v, v)]) }}",
    "{{ fmt.text(v) }} and more",
    "{{ fmt.indent(2, v) }}",
    "{{ fmt.link_file(v, 'docs/a b(c).md') }}",
)


@pytest.mark.parametrize("call", MACROS)
@pytest.mark.parametrize("value", HOSTILE)
def test_a_hostile_text_renders_as_that_text_in_every_macro(call, value):
    plain = tokens(render_macro(call, "plain"))
    hostile = tokens(render_macro(call, value))
    assert shape(hostile) == shape(plain)  # no block, link, emphasis or HTML of its own
    assert texts(hostile) == [t.replace("plain", folded(value)) for t in texts(plain)]


def test_md_escape_leaves_ordinary_text_alone():
    # the committed dossiers' texts: nothing to escape but the Markdown syntax characters
    plain = "Warning lead time (ECREQ-2), -3.2 ms, 4 m/s^2 #3"
    assert md_escape(plain) == plain
    assert md_escape("in_range → warned") == "in\\_range → warned"
    assert md_escape("2024 was a year. 1.5 s") == "2024 was a year. 1.5 s"
    assert md_escape("1. first") == "1\\. first" and md_escape("# h") == "\\# h" and md_escape("---") == "\\---"


@pytest.mark.parametrize(
    "text",
    [
        "aebcheck run m.yaml",
        "a ``` b",
        "x\n```\n<img src=x onerror=alert(1)>",
        "````\n`````` y ``",
        "`",
        "ends with ```",
    ],
)
def test_a_code_block_fence_is_longer_than_any_backtick_run_inside(text):
    md = f"before\n\n{md_code_block(text, 'sh')}\n\nafter <b>\n"
    ts = parser().parse(md)
    fences = [t for t in ts if t.type == "fence"]
    assert len(fences) == 1 and fences[0].content == text + "\n" and fences[0].info == "sh"
    assert not [t for t in tokens(md) if t.type.startswith("html") and "<b>" not in t.content]
    assert ts[-2].children[0].content == "after "  # the text after the block is outside the fence


def hostile_results(values) -> dict:
    """The synthetic results with every title, text and description of the model and the
    results, the model path and a --set value replaced by ``values`` in turn."""
    data = copy.deepcopy(synthetic_results(runs=200).to_dict())
    counter = iter(range(10**6))

    def walk(node):
        if isinstance(node, dict):
            for key, value in node.items():
                if key in ("title", "text", "description", "rationale", "series") and isinstance(value, str):
                    node[key] = values[next(counter) % len(values)]
                else:
                    walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(data)
    data["model"]["path"] = values[1 % len(values)] + ".yaml"
    data["model"]["overrides"] = {"title": values[0]}
    return data


def test_hostile_model_and_results_texts_cannot_inject_into_dossier_md(tmp_path):
    plain = [f"plain{k}x" for k in range(len(HOSTILE))]
    hostile = [h + INLINE for h in HOSTILE]
    ref = tokens(render_dossier(hostile_results(plain), tmp_path, ("md",))["dossier.md"].decode())
    md = render_dossier(hostile_results(hostile), tmp_path, ("md",))["dossier.md"].decode()
    got = tokens(md)
    raw = [t.content for t in got if t.type.startswith("html") and not OWN_HTML.fullmatch(t.content)]
    assert not raw  # no raw HTML but the templates' own anchors and <code>
    assert shape(got) == shape(ref)  # the same headings, tables, links, images, lists (none)
    assert [t.attrGet("href") for t in got if t.type == "link_open"] == [
        t.attrGet("href") for t in ref if t.type == "link_open"
    ]
    # every text round-trips: what the plain render shows, with each plain text replaced
    assert texts(got) == [re.sub(r"plain(\d+)x", lambda m: folded(hostile[int(m[1])]), t) for t in texts(ref)]
    fences = [t.content for t in got if t.type == "fence"]
    assert len(fences) == len([t for t in ref if t.type == "fence"]) >= 2
    assert any(hostile[0] in f and hostile[1] in f for f in fences)  # the commands verbatim, path and --set
    html = parser().render(md)
    assert "<img src=x" not in html and "<script" not in html and "<div" not in html


def sweep_document(values) -> dict:
    """A sweep.json of two configurations whose model path, lever values and
    requirement titles are ``values``."""
    lever = "functions.data_acquisition.activation.periodic.frequency"
    decision = {
        "id": "ECREQ-2",
        "level": "ECREQ",
        "verdict": "pass",
        "runs": 100,
        "violations": 0,
        "missing": 0,
        "violation_rate": 0.0,
        "interval": [0.0, 0.03],
        "confidence": 0.95,
        "max_violation_rate": 0.01,
        "runs_to_decide": None,
    }
    return {
        "format": 1,
        "kind": "sweep",
        "tool": {"name": "aebcheck", "version": "0.1.0"},
        "created": "1970-01-01T00:00:00Z",
        "model": {"path": values[2], "sha256": "ab" * 32},
        "seed": 1,
        "common_random_numbers": True,
        "runs": 100,
        "levers": [{"path": lever, "unit": "", "values": [{"text": values[0]}, {"text": values[1]}]}],
        "requirements": [
            {"id": "ECREQ-2", "level": "ECREQ", "title": values[3], "max_violation_rate": 0.01, "confidence": 0.95}
        ],
        "configurations": [
            {
                "index": k,
                "values": {lever: values[k]},
                "model_sha256": f"{k}" * 64,
                "runs": 100,
                "verdict": "pass",
                "requirements": [decision],
            }
            for k in (0, 1)
        ],
    }


def test_hostile_sweep_texts_cannot_inject_into_sweep_md():
    plain = [f"plain text {k}" for k in range(4)]
    ref = tokens(sweep_report.render("md", sweep_document(plain)))
    got = tokens(sweep_report.render("md", sweep_document([h + INLINE for h in HOSTILE])))
    assert not [t.content for t in got if t.type.startswith("html") and not OWN_HTML.fullmatch(t.content)]
    assert shape(got) == shape(ref)
    shown = "\n".join(texts(got))
    assert all(folded(v + INLINE) in shown for v in HOSTILE[:3])
