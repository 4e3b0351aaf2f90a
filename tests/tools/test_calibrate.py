"""jkrdem calibrate: the searches on known functions, the command line, and the pull-off
template against the closed form F_c = 3 pi gamma R* (R* = R/2, R = 1 mm)."""
import json
import math
import shutil
from pathlib import Path

import pytest

from jkrdem.core.errors import InputError
from jkrdem.tools.calibrate import calibrate, main, parse
from jkrdem.tools.calibrate.search import (CalibrationError, bracket_1d, local_slope,
                                           refine_2d)

TINY = Path(__file__).with_name("in.tiny")
R_STAR = 0.5e-3


def batch(f):
    return lambda points: [None if f(*p) is None else tuple(f(*p)) for p in points]


def test_bracket_finds_the_root_of_a_curved_monotone_response():
    s = bracket_1d(batch(lambda x: (math.tanh(3 * x) + 0.5 * x,)), 0.0, 2.0, 1.0, 1e-6, 20)
    assert s.converged and len(s.points) <= 12
    x = s.points[s.best][0]
    assert math.tanh(3 * x) + 0.5 * x == pytest.approx(1.0, abs=1e-6)
    assert local_slope(s, x, 1.0) == pytest.approx(3 / math.cosh(3 * x) ** 2 + 0.5, rel=0.05)


def test_bracket_refuses_a_target_the_bounds_do_not_reach():
    with pytest.raises(CalibrationError, match="outside the responses the bounds give"):
        bracket_1d(batch(lambda x: (x,)), 0.0, 1.0, 3.0, 1e-3, 10)


def test_grid_refinement_fits_two_parameters_to_two_targets():
    f = batch(lambda a, b: (a + 0.3 * b ** 2, b - 0.2 * a))
    s = refine_2d(f, (0, 0), (2, 2), (1.2, 0.5), (0.01, 0.01), 30)
    assert s.converged and len(s.points) <= 20
    a, b = s.points[s.best]
    assert a + 0.3 * b ** 2 == pytest.approx(1.2, abs=0.01)
    assert b - 0.2 * a == pytest.approx(0.5, abs=0.01)


def test_command_line_mistakes():
    with pytest.raises(InputError, match="did you mean heap"):
        parse(["--template", "heep", "--target", "angle=30"])
    with pytest.raises(InputError, match="did you mean angle"):
        parse(["--template", "heap", "--target", "angel=30"])
    with pytest.raises(InputError, match="did you mean --target"):
        parse(["--template", "heap", "--targets", "angle=30"])
    with pytest.raises(InputError, match="as many targets"):
        parse([str(TINY), "--param", "gamma", "0.01", "0.2", "--param", "E", "1e6", "1e8",
               "--target", "c_fp=1"])
    with pytest.raises(InputError, match="LO < HI"):
        parse([str(TINY), "--param", "gamma", "0.2", "0.01", "--target", "c_fp=1"])
    assert parse(["--list-templates"]) is None


@pytest.fixture(scope="module")
def pulloff(tmp_path_factory):
    out = tmp_path_factory.mktemp("cal") / "pulloff"
    gamma = 0.05
    target = 3 * math.pi * gamma * R_STAR
    argv = ["--template", "pulloff", "--target", f"F={target!r}", "--workers", "2",
            "--out", str(out), "--quiet"]
    return gamma, target, argv, out, calibrate(parse(argv))


def test_pulloff_recovers_the_surface_energy_of_the_closed_form(pulloff):
    gamma, target, argv, out, report = pulloff
    assert report["converged"], report["why"]
    assert report["fit"]["gamma"] == pytest.approx(gamma, rel=0.01)
    assert report["response_at_fit"]["F"] == pytest.approx(target, rel=0.001)
    assert report["search_runs"] <= 8 and report["seed_runs"] == 0
    assert json.loads((out / "calibration.json").read_text())["fit"] == report["fit"]
    assert (out / "calibration.png").is_file()


def test_pulloff_calibration_resumes(pulloff, capsys):
    gamma, target, argv, out, report = pulloff
    assert main(argv) == 0
    again = json.loads((out / "calibration.json").read_text())
    assert again["fit"] == report["fit"] and all(r["resumed"] for r in again["runs"])
    assert "gamma = 0.05" in capsys.readouterr().out


def test_own_script_with_an_expression_target(tmp_path):
    # in.tiny after 200 steps: the force on the puller falls with gamma (more adhesion)
    script = tmp_path / "in.tiny"
    shutil.copy(TINY, script)
    report = calibrate(parse([str(script), "--param", "gamma", "0.02", "0.1", "--target",
                              "c_fp=1e-4", "--tol", "1%", "-var", "steps", "200",
                              "--out", str(tmp_path / "out"), "--quiet"]))
    assert report["converged"]
    assert report["response_at_fit"]["c_fp"] == pytest.approx(1e-4, rel=0.01)
    assert 0.02 < report["fit"]["gamma"] < 0.1


def test_heap_template_machinery_on_a_short_run(tmp_path):
    # a small column (-var H), short runs: not a heap at rest, but every part of the template
    # (insertion seeds, the Python response, the bracket, the seed runs) once
    report = calibrate(parse(["--template", "heap", "--target", "angle=25", "-var", "settle",
                              "2000", "-var", "rest", "3000", "-var", "H", "0.025",
                              "--max-runs", "3", "--seeds", "1", "--out", str(tmp_path),
                              "--quiet"]))
    runs = report["runs"]
    assert [r["kind"] for r in runs] == ["search"] * report["search_runs"] + ["seeds"]
    assert all(r["status"] == "ok" and math.isfinite(r["responses"]["angle"]) for r in runs)
    assert runs[0]["params"]["mur"] == 0.02 and runs[1]["params"]["mur"] == 0.6
    assert runs[1]["responses"]["angle"] > runs[0]["responses"]["angle"]
    assert runs[-1]["case"].endswith("seed=15485863")
    assert math.isfinite(report["fit_std"]["mur"])
    assert (tmp_path / "calibration.png").is_file()


def test_two_parameters_to_two_targets_on_own_script(tmp_path):
    # in.tiny: the sphere diameter d (its own equal-style variable, overridden by -var as on
    # the command line) sets the mass; gamma and d together set the force after 200 steps
    d, rho = 0.0021, 2500.0
    mass = rho * math.pi * d ** 3 / 6
    report = calibrate(parse([str(TINY), "--param", "gamma", "0.02", "0.1", "--param", "d",
                              "0.0015", "0.0025", "--target", "c_fp=1e-4", "--target",
                              f"mass[2]={mass!r}", "--tol", "2%", "-var", "steps", "200",
                              "--max-runs", "24", "--workers", "2", "--out",
                              str(tmp_path / "out"), "--quiet"]))
    assert report["converged"], report["why"]
    assert report["fit"]["d"] == pytest.approx(d, rel=0.02)
    assert report["response_at_fit"]["c_fp"] == pytest.approx(1e-4, rel=0.02)
    assert report["search_runs"] <= 24 and len(report["slope"]) == 2
    assert (tmp_path / "out" / "calibration.png").is_file()


def test_unreachable_target_says_what_the_bounds_give(tmp_path):
    with pytest.raises(CalibrationError, match="outside the responses the bounds give"):
        calibrate(parse([str(TINY), "--param", "gamma", "0.02", "0.1", "--target", "c_fp=1",
                         "-var", "steps", "100", "--out", str(tmp_path), "--quiet"]))
    report = json.loads((tmp_path / "calibration.json").read_text())
    assert not report["converged"] and len(report["runs"]) == 2
