"""``jkrdem validate`` options, errors and verdicts, with stand-in cases (no engine runs)."""
from __future__ import annotations

import json

import pytest

from jkrdem.core.errors import InputError, JkrdemError
from jkrdem.tools import validate
from jkrdem.tools.validate import registry, report, runner
from jkrdem.tools.validate.result import CaseResult, Check, Panel, Series


def _case(error: float, name: str = "fake"):
    def run(quick: bool) -> CaseResult:
        return CaseResult(name, "A stand-in case", "y = x", "docs/spec.md §0",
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


@pytest.fixture
def forked(monkeypatch):
    """Stand-in cases exist only in this process: forked workers see them (they use no
    OpenMP, so forking this test process is safe for them)."""
    monkeypatch.setattr(runner, "start_method", lambda: "fork")


def test_jobs_one_and_two_give_the_same_report(monkeypatch, tmp_path, forked):
    cases = {"a": (_case(0.0, "a"), 0.1, 0.1), "b": (_case(0.05, "b"), 0.1, 0.1)}
    monkeypatch.setattr(registry, "CASES", cases)
    docs = []
    for jobs in ("1", "2"):
        out = tmp_path / jobs
        assert validate.main(["--quiet", "--jobs", jobs, "--out", str(out)]) == 0
        doc = json.loads((out / "results.json").read_text())
        docs.append([(c["name"], c["checks"]) for c in doc["cases"]])
    assert docs[0] == docs[1]


def test_a_worker_that_dies_fails_its_cases(monkeypatch, tmp_path, forked):
    import os

    def die(quick):
        os._exit(3)                  # in the forked worker only (two families: two workers)
    monkeypatch.setattr(registry, "CASES", {"ok": (_case(0.0, "ok"), 0.1, 0.1),
                                            "dies": (die, 0.1, 0.1)})
    assert validate.main(["--quiet", "--jobs", "2", "--out", str(tmp_path)]) == 1
    doc = json.loads((tmp_path / "results.json").read_text())
    verdict = {c["name"]: c["passed"] for c in doc["cases"]}
    assert verdict == {"ok": True, "dies": False}
    assert "exit code 3" in (tmp_path / "report.html").read_text()


def test_jobs_must_be_positive():
    with pytest.raises(InputError, match="--jobs must be at least 1"):
        validate.main(["--jobs", "0"])


def test_workers_are_spawned_once_this_process_has_started_openmp():
    """libgomp aborts a forked child that uses OpenMP after its parent did (every case failed
    so when the whole suite ran before tests/validate): such a process spawns its workers."""
    import numpy as np
    from jkrdem.integrate.kernels import max_speed
    max_speed(np.ones((4, 3)))           # a parallel kernel: numba's OpenMP threads start
    assert runner.start_method() == "spawn"


def test_spawned_workers_run_real_cases(monkeypatch, tmp_path):
    monkeypatch.setattr(runner, "start_method", lambda: "spawn")
    out = tmp_path / "spawned"
    assert validate.main(["--quiet", "--quick", "--jobs", "2", "--out", str(out),
                          "--case", "hertz_restitution", "--case", "capillary_bridge"]) == 0
    doc = json.loads((out / "results.json").read_text())
    assert [c["passed"] for c in doc["cases"]] == [True, True]
