"""What the run summary says is true of the run (issue 12, misleading messages): wall contacts
are counted, the JKR neck is named only for the model that has one, the Hertz contact time only
for Hertz-type springs, and a wall line names the wall's material type."""
import jkrdem
from helpers import make_sim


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
