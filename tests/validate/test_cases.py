"""``jkrdem validate``: the registry's cases run once in --quick mode through the tool itself
(module-scoped fixture); every check of every case must be within its tolerance, and the
report (report.html, the PNGs, results.json) must be whole and well formed. The cases are the
physics tests' own closed forms (jkrdem.tools.validate.theory), so a broken contact law fails
here as it fails in tests/contact."""
from __future__ import annotations

import base64
import json
from html.parser import HTMLParser

import pytest

from jkrdem.tools import validate
from jkrdem.tools.validate.registry import CASES

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("validate")
    status = validate.main(["--quick", "--quiet", "--out", str(out)])
    doc = json.loads((out / "results.json").read_text())
    return {"out": out, "status": status, "doc": doc,
            "cases": {c["name"]: c for c in doc["cases"]}}


@pytest.mark.parametrize("name", list(CASES))
def test_case_passes_within_its_tolerance(report, name):
    case = report["cases"][name]
    assert case["checks"], name
    for check in case["checks"]:
        assert check["error"] is not None, (name, check)
        assert check["error"] <= check["tolerance"], (name, check["name"], check["error"],
                                                      check["tolerance"])
        assert check["passed"] and check["why"] and check["metric"]
    assert case["passed"]
    assert case["theory"] and case["spec"].startswith("docs/spec.md §")


def test_exit_status_and_json(report):
    assert report["status"] == 0
    meta = report["doc"]["meta"]
    assert meta["quick"] is True and meta["passed"] is True
    assert [c["name"] for c in report["doc"]["cases"]] == list(CASES)


class _Tags(HTMLParser):
    def __init__(self):
        super().__init__()
        self.stack, self.imgs, self.links, self.errors = [], [], [], []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src", ""))
        elif tag not in ("meta", "br"):          # void elements have no end tag
            self.stack.append(tag)
        if tag == "a" and "href" in a:
            self.links.append(a["href"])

    def handle_endtag(self, tag):
        if not self.stack or self.stack.pop() != tag:
            self.errors.append(tag)


def test_report_html_is_self_contained_and_well_formed(report):
    pytest.importorskip("matplotlib")        # the test extra has it; without it: no figures
    out = report["out"]
    text = (out / "report.html").read_text(encoding="utf-8")
    parser = _Tags()
    parser.feed(text)
    assert not parser.errors and not parser.stack
    assert text.index("<h2>Summary</h2>") < text.index('<section id="')
    pngs = sorted(out.glob("*.png"))
    assert {p.stem for p in pngs} == set(CASES)
    for p in pngs:
        assert p.read_bytes().startswith(PNG_MAGIC)
        assert p.name in parser.links
    assert len(parser.imgs) == len(pngs)
    for src in parser.imgs:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1]).startswith(PNG_MAGIC)
    for name in CASES:
        assert f'id="{name}"' in text
    assert not list(out.glob(".*.tmp"))          # atomic writes left no temporary file
