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
