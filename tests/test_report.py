"""What the run summary says is true of the run (issue 12, misleading messages): wall contacts
are counted, the JKR neck is named only for the model that has one, the Hertz contact time only
for Hertz-type springs, and a wall line names the wall's material type."""
import pytest

import jkrdem
from helpers import hertz_lines, make_sim


def _resting_sphere(model: str, wall_type: int = 1) -> jkrdem.Simulation:
    sim = make_sim(model)
    if "hooke" in model:
        sim.set_property("characteristicVelocity", "scalar", [0.1])
    sim.quiet = False
    sim.add_particles([[0.0, 0.0, -0.05 + 0.99e-3]], radius=1e-3, density=2500.0,
                      v=[[0.0, 0.0, -0.01]])
    sim.add_fix(jkrdem.PlaneWall("floor", model, "zplane", -0.05, material_type=wall_type))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-7
    sim.run(10)
    return sim


def _line(sim, start: str) -> str:
    return next(m for m in sim.messages if m.startswith(start))


def test_sphere_on_a_wall_counts_one_wall_contact():
    sim = _resting_sphere("model hertz tangential history")
    assert _line(sim, "Contacts:").startswith(
        "Contacts: 0 between particles (mean coordination 0), 1 with walls")


def test_neck_named_only_for_jkr_general():
    hertz = _resting_sphere("model hertz tangential history")
    assert "JKR neck" not in _line(hertz, "Contacts:")
    jkr = _resting_sphere("model jkr/general tangential history")
    assert "0 held in the JKR neck" in _line(jkr, "Contacts:")


def test_hertz_contact_time_not_reported_for_hooke():
    hooke = _resting_sphere("model hooke tangential history")
    assert not any(m.startswith("Hertz contact time") for m in hooke.messages)
    hertz = _resting_sphere("model hertz tangential history")
    assert any(m.startswith("Hertz contact time") for m in hertz.messages)


def test_wall_line_names_the_wall_material():
    sim = _resting_sphere("model hertz tangential history")
    assert any(m.strip().startswith("wall floor (material type 1) / particle type 1 (hertz)")
               for m in sim.messages)


def test_batch_log_gets_progress_lines_with_rate_and_time_left(monkeypatch):
    """Without a terminal (stdout redirected) a run that lasts longer than
    ``PROGRESS_AFTER_S`` logs a line per tenth; quiet runs and short ones log none."""
    from jkrdem import report
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 0.0)
    sim = make_sim("model hertz tangential history")
    sim.quiet = False
    sim.add_particles([[0.0, 0.0, 0.0]], radius=1e-3, density=2500.0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-7
    sim.run(100)
    lines = [m for m in sim.messages if m.startswith("progress:")]
    assert len(lines) == 9
    assert lines[0].startswith("progress: step 10 (10% of this run of 100), ")
    assert "steps/s" in lines[0] and lines[0].endswith(" s left")
    assert sim.step == 100
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 1e9)
    sim.run(100)
    assert len([m for m in sim.messages if m.startswith("progress:")]) == 9
    sim.quiet = True
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 0.0)
    sim.run(100)
    assert len([m for m in sim.messages if m.startswith("progress:")]) == 9


def test_duration_text():
    from jkrdem.report import _duration
    assert _duration(42.4) == "42 s" and _duration(125) == "2 min 05 s"
    assert _duration(7322) == "2 h 02 min"


SCRIPT = """\
units si
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
create_box 1 box
""" + hertz_lines(E=5e6) + """timestep 1e-7
create_atoms 1 single 0 0 0 units box
set atom 1 diameter 0.002 density 2500
fix nve all nve/sphere
run 40
run 160
"""


def _script_sim():
    sim = jkrdem.Simulation(quiet=False)
    from jkrdem.script import ScriptRunner
    return sim, ScriptRunner(sim, thermo=False)


def test_batch_log_gives_the_whole_scripts_share_and_time_left(monkeypatch):
    from jkrdem import report
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 0.0)
    sim, runner = _script_sim()
    runner.run_text(SCRIPT, "in.progress")
    lines = [m for m in sim.messages if m.startswith("progress:")]
    assert len(lines) == 9 + 9
    assert lines[0].startswith("progress: step 4 (10% of this run of 40), ")
    assert lines[0].endswith(" left") and "; script 2% of 200 steps, " in lines[0]
    # the second run's first tenth: 40 + 16 of 200 steps
    assert "; script 28% of 200 steps, " in lines[9]
    assert sim.script_progress is None          # closed with the script


def test_a_script_of_short_runs_logs_each_tenth_of_the_script(monkeypatch):
    from jkrdem import report
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 1e9)          # no run is long
    monkeypatch.setattr(report, "SCRIPT_PROGRESS_AFTER_S", 0.0)
    sim, runner = _script_sim()
    runs = "run 10\n" * 20
    runner.run_text(SCRIPT.replace("run 40\nrun 160\n", runs), "in.short")
    lines = [m for m in sim.messages if m.startswith("progress:")]
    # runs of 10 steps: a line each time the script passes another tenth (never at the end
    # of a run, where the run summary follows), 10 % to 90 %
    shares = [line.split("; script ")[1].split("%")[0] for line in lines]
    assert shares == [str(10 * k) for k in range(1, 10)]
    assert all("of 200 steps" in line for line in lines)


@pytest.fixture
def bars(monkeypatch):
    """A terminal (stdout says it is a TTY), and every rich progress bar made, in order."""
    import sys

    import rich.progress
    made = []

    class Counted(rich.progress.Progress):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            made.append(self)

    monkeypatch.setattr(rich.progress, "Progress", Counted)
    monkeypatch.setattr(sys.stdout, "isatty", lambda: True)
    return made


def test_on_a_terminal_one_bar_spans_every_run_of_the_script(bars):
    sim, runner = _script_sim()
    runner.run_text(SCRIPT, "in.bar")
    assert len(bars) == 1
    task = bars[0].tasks[0]
    assert task.total == 200 and task.completed == 200 and bars[0].live.is_started is False


def test_a_script_of_unknown_length_keeps_the_per_run_bar(bars):
    sim, runner = _script_sim()
    runner.run_text(SCRIPT.replace("run 160", "variable n equal 160\nrun ${n}"), "in.bars")
    assert len(bars) == 2 and [t.total for p in bars for t in p.tasks] == [40, 160]


def test_runs_shorter_than_ten_steps_inside_a_script_log_without_dividing_by_zero(monkeypatch):
    # the movingMeshGran tutorial's 'run 30000 upto' is a run of one step
    from jkrdem import report
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(report, "SCRIPT_PROGRESS_AFTER_S", 0.0)
    sim, runner = _script_sim()
    runner.run_text(SCRIPT.replace("run 40\nrun 160\n", "run 1\nrun 3\nrun 196\n"), "in.one")
    assert sim.step == 200
    assert any("; script " in m for m in sim.messages if m.startswith("progress:"))


def test_a_script_of_one_run_does_not_repeat_the_run_as_the_script(monkeypatch):
    from jkrdem import report
    monkeypatch.setattr(report, "PROGRESS_AFTER_S", 0.0)
    sim, runner = _script_sim()
    runner.run_text(SCRIPT.replace("run 40\nrun 160\n", "run 200\n"), "in.single")
    lines = [m for m in sim.messages if m.startswith("progress:")]
    assert len(lines) == 9 and not any("; script " in m for m in lines)
