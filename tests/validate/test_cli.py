"""``jkrdem validate`` options, errors and verdicts, with stand-in cases (no engine runs)."""
from __future__ import annotations

import json

import pytest

from jkrdem.core.errors import InputError, JkrdemError
from jkrdem.tools import validate
from jkrdem.tools.validate import registry, report
from jkrdem.tools.validate.result import CaseResult, Check, Panel, Series


def _case(error: float):
    def run(quick: bool) -> CaseResult:
        return CaseResult("fake", "A stand-in case", "y = x", "docs/spec.md §0",
                          [Check("y", error, 0.1, "|y − x|", "a test")],
                          [Panel("x (m)", "y (m)", [Series("theory: y = x", [0, 1], [0, 1],
                                                           "theory"),
                                                    Series("measured", [0, 1], [0, 1 + error])],
                                 "stand-in")])
    return run


@pytest.fixture
def fake(monkeypatch):
    def use(error):
        monkeypatch.setattr(registry, "CASES", {"fake": (_case(error), 0.1, 0.1)})
    return use


def test_failing_case_exits_1_and_is_reported(fake, tmp_path):
    fake(0.5)
    assert validate.main(["--quiet", "--out", str(tmp_path)]) == 1
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["meta"]["passed"] is False and doc["cases"][0]["checks"][0]["passed"] is False
    assert "FAIL" in (tmp_path / "report.html").read_text()


def test_crashing_case_is_a_failed_case(monkeypatch, tmp_path):
    def boom(quick):
        raise RuntimeError("kernel exploded")
    monkeypatch.setattr(registry, "CASES", {"boom": (boom, 0.1, 0.1)})
    assert validate.main(["--quiet", "--out", str(tmp_path)]) == 1
    assert "kernel exploded" in (tmp_path / "report.html").read_text()


def test_line_per_case_progress_when_not_a_terminal(fake, tmp_path, capsys):
    fake(0.0)
    assert validate.main(["--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "validate [1/1] fake: pass" in err and "left" in err
    assert validate.main(["--quiet", "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().err == ""


def test_without_matplotlib_the_report_says_so_once(fake, tmp_path, monkeypatch):
    fake(0.0)
    monkeypatch.setattr(report, "_pyplot", lambda: None)
    assert validate.main(["--quiet", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "report.html").read_text()
    assert text.count("pip install 'jkrdem[plot]'") == 1
    assert not list(tmp_path.glob("*.png")) and "<img" not in text
    assert "fake" in text and "0.1" in text


@pytest.mark.parametrize("argv, match", [
    (["--bogus"], "unrecognized arguments"),
    (["--case", "hertz_restitutoin"], "did you mean hertz_restitution"),
    (["--out"], "expected one argument"),
])
def test_bad_options_are_input_errors(argv, match, tmp_path):
    with pytest.raises(InputError, match=match):
        validate.main(argv)


def test_unwritable_out_is_an_input_error(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(JkrdemError, match="cannot write"):
        validate.main(["--quiet", "--out", str(blocker / "report")])


def test_cli_prints_one_line(tmp_path, capsys):
    from jkrdem.cli import main
    assert main(["validate", "--bogus"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unrecognized arguments" in err[0]
