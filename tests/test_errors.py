"""Bad input through the Python API: one exception family (jkrdem.JkrdemError), a message that
names the offending token, what is allowed, and a suggestion."""
import pytest

import jkrdem
from helpers import make_sim, place_pair


def _err(excinfo):
    text = str(excinfo.value)
    assert isinstance(excinfo.value, jkrdem.JkrdemError)
    assert "\n" not in text          # one line
    return text


def test_unknown_normal_model_suggests():
    sim = make_sim("model hertz")
    with pytest.raises(jkrdem.InputError) as ei:
        sim.set_pair_model("model jkrr tangential history")
    text = _err(ei)
    assert "jkrr" in text and "did you mean jkr?" in text and "jkr/general" in text


def test_unknown_keyword_lists_allowed_and_suggests():
    sim = make_sim("model hertz")
    with pytest.raises(jkrdem.InputError) as ei:
        sim.set_pair_model("model jkr/general tangential history settings breakat pulloff")
    text = _err(ei)
    assert "breakat" in text and "did you mean breakAt?" in text and "tangential_damping" in text


def test_unknown_property_suggests():
    sim = make_sim("model hertz")
    with pytest.raises(jkrdem.InputError) as ei:
        sim.set_property("youngModulus", "peratomtype", [1e7])
    assert "did you mean youngsModulus?" in _err(ei)


@pytest.mark.parametrize("model,missing,who", [
    ("model hertz tangential history", "coefficientFriction", "tangential model history"),
    ("model jkr tangential history", "cohesionEnergyDensity", "normal model jkr"),
    ("model hooke tangential history", "characteristicVelocity", "normal model hooke"),
])
def test_missing_property_names_the_model_that_needs_it(model, missing, who):
    sim = jkrdem.Simulation(quiet=True)
    sim.create_box((0, 0, 0), (0.01, 0.01, 0.01), 1, boundary=("f", "f", "f"))
    sim.add_particles([[0.005, 0.005, 0.005]], radius=1e-3, density=2500.0)
    props = {"youngsModulus": ("peratomtype", [1e7]), "poissonsRatio": ("peratomtype", [0.25]),
             "coefficientRestitution": ("peratomtypepair", [[0.5]]),
             "coefficientFriction": ("peratomtypepair", [[0.5]])}
    props.pop(missing, None)
    for name, (kind, values) in props.items():
        sim.set_property(name, kind, values)
    sim.set_pair_model(model)
    with pytest.raises(jkrdem.InputError) as ei:
        sim.run(0)
    text = _err(ei)
    assert missing in text and who in text and "property/global" in text


def test_young_modulus_below_si_limit():
    sim = jkrdem.Simulation(units="si", quiet=True)
    with pytest.raises(jkrdem.PhysicsError) as ei:
        sim.set_property("youngsModulus", "peratomtype", [1e6])
    text = _err(ei)
    assert "5e+06" in text and "soft_particles yes" in text and "type 1" in text
    sim.set_soft_particles(True)
    sim.set_property("youngsModulus", "peratomtype", [1e6])       # now only a warning
    cgs = jkrdem.Simulation(units="cgs", quiet=True)
    cgs.set_property("youngsModulus", "peratomtype", [1e6])       # cgs limit is 5e5
    with pytest.raises(jkrdem.PhysicsError):
        cgs.set_property("youngsModulus", "peratomtype", [4e5])


def test_asymmetric_matrix():
    sim = jkrdem.Simulation(quiet=True)
    with pytest.raises(jkrdem.InputError) as ei:
        sim.set_property("coefficientFriction", "peratomtypepair", [[0.5, 0.3], [0.4, 0.5]])
    assert "symmetric" in _err(ei)


@pytest.mark.parametrize("e", [0.05, 0.0, 1.01])
def test_restitution_outside_range(e):
    sim = jkrdem.Simulation(quiet=True)
    with pytest.raises(jkrdem.PhysicsError):
        sim.set_property("coefficientRestitution", "peratomtypepair", [[e]])


def test_disable_normal_when_bonded_needs_bond_model():
    sim = make_sim("model hertz")
    with pytest.raises(jkrdem.InputError) as ei:
        sim.set_pair_model("model jkr settings disableNormalWhenBonded on")
    assert "bond" in _err(ei)
    sim.set_pair_model("model jkr settings disableNormalWhenBonded off")


def test_limit_force_refused_for_jkr():
    with pytest.raises(jkrdem.InputError) as ei:
        make_sim("model jkr settings limitForce on")
    assert "limitForce" in _err(ei)


def test_blow_up_names_step_particle_and_time_step():
    """Two overlapping spheres with a time step far above the Rayleigh time blow up; the run
    stops naming the step, the particle and the time step as the likely cause."""
    sim = make_sim("model hertz tangential history", lo=(-0.01,) * 3, hi=(0.01,) * 3)
    place_pair(sim, 1e-3, 1e-3, gap=-4e-4)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-3
    with pytest.raises(jkrdem.SimulationError) as ei:
        sim.run(1000)
    text = _err(ei)
    assert ei.value.step is not None and f"step {ei.value.step}" in text
    assert f"particle {ei.value.particle_id}" in text and "time step" in text
    assert "Rayleigh" in text


def test_particle_leaving_fixed_box():
    sim = make_sim("model hertz tangential history", lo=(0, 0, 0), hi=(0.01, 0.01, 0.01))
    sim.add_particles([[0.005, 0.005, 0.009]], radius=1e-3, density=2500.0, v=[[0, 0, 1.0]])
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-5
    with pytest.raises(jkrdem.SimulationError) as ei:
        sim.run(1000)
    text = _err(ei)
    assert "particle 1 left the fixed boundary along z" in text
    assert ei.value.step == 101       # 1 mm at 1 m/s = 100 steps of 10 µs, out on the next
