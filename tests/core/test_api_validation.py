"""Values no simulation can use are refused where they are given (issue 11): NaN, inf and
non-positive sizes, time steps and step counts, boxes beyond ±1e100; and what a run can survive
but a user would not mean is warned (particles deep inside each other, or at one point)."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import jkrdem
from helpers import make_sim, place_pair


@pytest.mark.parametrize("kwargs, message", [
    ({"radius": np.nan}, "radius must be a positive finite number, got nan"),
    ({"radius": np.inf}, "radius must be a positive finite number, got inf"),
    ({"radius": 0.0}, "radius must be a positive finite number, got 0.0"),
    ({"density": np.nan}, "density must be a positive finite number"),
    ({"x": [[np.nan, 0, 0]]}, "every position component must be finite"),
    ({"v": [[0, np.inf, 0]]}, "every velocity component must be finite"),
    ({"omega": [[0, 0, np.nan]]}, "every angular velocity component must be finite"),
])
def test_add_particles_refuses_non_finite_and_non_positive(kwargs, message):
    sim = make_sim("model hertz tangential history")
    args = {"x": [[0.0, 0.0, 0.0]], "radius": 1e-3, "density": 2500.0, **kwargs}
    with pytest.raises(jkrdem.InputError, match=message):
        sim.add_particles(args.pop("x"), **args)
    assert sim.state.n == 0


@pytest.mark.parametrize("name, value", [("diameter", np.nan), ("density", np.inf),
                                         ("x", np.nan), ("vz", -np.inf)])
def test_set_attribute_refuses_non_finite(name, value):
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    before = sim.state.x.copy(), sim.state.radius.copy()
    with pytest.raises(jkrdem.InputError, match=f"{name} must be a finite number"):
        sim.set_attribute(np.array([0]), name, value)
    assert np.array_equal(sim.state.x, before[0]) and np.array_equal(sim.state.radius, before[1])


@pytest.mark.parametrize("skin", [np.nan, np.inf, -1e-4])
def test_neighbor_skin_must_be_finite_and_non_negative(skin):
    sim = make_sim("model hertz tangential history")
    with pytest.raises(jkrdem.InputError, match="neighbor skin must be"):
        sim.set_neighbor(skin)


@pytest.mark.parametrize("dt", [0.0, -1e-6, np.nan, np.inf, "fast"])
def test_time_step_must_be_a_positive_finite_number(dt):
    sim = make_sim("model hertz tangential history")
    before = sim.dt
    with pytest.raises(jkrdem.InputError, match="time step must be"):
        sim.dt = dt
    assert sim.dt == before
    sim.dt = 2e-7
    assert sim.dt == 2e-7


@pytest.mark.parametrize("steps", [1.7, np.nan, "10", True])
def test_run_needs_a_whole_number_of_steps(steps):
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    with pytest.raises(jkrdem.InputError, match="run needs a whole number of steps"):
        sim.run(steps)
    assert sim.step == 0
    sim.run(np.int64(2))
    sim.run(3.0)            # a whole number written as a float, as a formula may give it
    assert sim.step == 5


@pytest.mark.parametrize("lo, hi", [((-1e300, 0, 0), (1e300, 1, 1)), ((0, 0, np.nan), (1, 1, 1)),
                                    ((0, 0, 0), (np.inf, 1, 1))])
def test_box_bounds_must_be_finite_and_moderate(lo, hi):
    sim = jkrdem.Simulation(quiet=True)
    with pytest.raises(jkrdem.InputError, match="must be finite numbers within"):
        sim.create_box(lo, hi, 1)


def test_kilometre_box_of_millimetre_spheres_runs():
    """The cell count of a ±3 km box with 2 mm cells overflowed int64 and the list build
    wrote out of bounds (a segfault): now the grid is coarsened. In a subprocess, so that a
    regression fails this test rather than killing the test run."""
    code = textwrap.dedent("""
        import sys
        sys.path.insert(0, {tests!r})
        from helpers import make_sim, place_pair
        import jkrdem
        sim = make_sim("model hertz tangential history")
        sim.box.lo[:] = -3000.0
        sim.box.hi[:] = 3000.0
        place_pair(sim, 1e-3, 1e-3, gap=-1e-5)
        sim.add_fix(jkrdem.NVESphere("nve"))
        sim.run(5)
        print("pairs", sim.neighbor.n_pairs)
    """).format(tests=str(__import__("pathlib").Path(__file__).parents[1]))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    assert "pairs 1" in out.stdout


def test_particles_at_one_point_are_warned_and_run():
    """Two centres at one point divided by zero inside the parallel pair loop ("SystemError:
    returned a result with an exception set"); now they exert no force, and the set-up says so."""
    sim = make_sim("model jkr tangential history")
    sim.add_particles([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], radius=1e-3, density=2500.0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.run(3)
    assert any("have their centres at one point" in m for m in sim.messages)
    assert np.isfinite(sim.state.x).all() and np.isfinite(sim.state.v).all()


def test_deep_start_overlaps_are_warned_once_with_counts():
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=-0.9e-3)         # 45 % of the radius
    sim.add_particles([[0.0, 0.01, 0.0], [0.0, 0.01 + 2e-3 - 1e-6, 0.0]], radius=1e-3,
                      density=2500.0)              # 0.05 %: a resting contact, not counted
    sim.dt = 1e-8
    sim.run(0)
    sim.run(0)
    warned = [m for m in sim.messages if "start overlapping" in m]
    assert len(warned) == 1
    assert "1 pairs start overlapping by more than 10% of the smaller radius, the largest 90%" \
        in warned[0]


def test_moving_particles_between_runs_ends_their_contacts():
    """``set`` between runs may take a particle out of its contacts: the next set-up drops
    them (it used to stop the run with 'contacts lost their history')."""
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=-1e-5)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.run(10)
    assert sim.contact_stats()["contacts"] == 1
    sim.set_attribute(np.array([1]), "x", float(sim.state.x[1, 0]) + 0.01)
    sim.run(10)
    assert sim.contact_stats()["contacts"] == 0


def test_contact_lost_within_a_run_names_step_and_particles():
    """A contact held at Δt = 10 ns, then Δt = 1 ms (thousands of times its time scale): the
    spheres pass through each other and leave the list's reach within one step. The run stops
    naming the step, the pair and the likely cause."""
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=-1e-6, v_rel=-20.0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.set_neighbor(1e-4)
    sim.dt = 1e-8
    sim.run(2)                  # the contact is in the history (overlap 1 µm, 0.2 µm a step)
    sim.dt = 1e-3
    with pytest.raises(jkrdem.SimulationError) as err:
        sim.run(5)
    text = str(err.value)
    assert "step 4:" in text and "particles 1 and 2" in text
    assert "time step is probably too large" in text and err.value.step == 4


def test_two_integrators_on_the_same_particles_are_warned():
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    sim.add_fix(jkrdem.NVESphere("nve1"))
    sim.add_fix(jkrdem.NVESphere("nve2"))
    sim.run(0)
    assert any("fixes nve1 and nve2 both integrate 2 particles" in m for m in sim.messages)


def test_plane_outside_the_box_is_warned_and_nan_refused():
    sim = make_sim("model hertz tangential history")
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    sim.add_fix(jkrdem.PlaneWall("floor", "model hertz tangential history", "zplane", -1.0,
                                 material_type=1))
    sim.run(0)
    assert any("wall floor: zplane -1 lies outside the box (z from -0.05 to 0.05)" in m
               for m in sim.messages)
    with pytest.raises(jkrdem.InputError, match="zplane position must be a finite number"):
        jkrdem.PlaneWall("w", "model hertz tangential history", "zplane", np.nan, 1)
    with pytest.raises(jkrdem.InputError, match="zcylinder radius must be a finite number"):
        jkrdem.CylinderWall("c", "model hertz tangential history", "zcylinder", np.nan, 0, 0, 1)


@pytest.mark.parametrize("factor", [0.0, -1.0, np.nan])
def test_mesh_scale_must_be_positive(factor):
    mesh = jkrdem.TriangleMesh(np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], dtype=float), 1)
    with pytest.raises(jkrdem.InputError, match="mesh scale must be a positive finite number"):
        mesh.scale(factor)


def test_property_for_the_wrong_number_of_types_is_refused_where_given():
    sim = make_sim("model hertz tangential history")         # a box of one type
    with pytest.raises(jkrdem.InputError, match="needs 1 values for the box's 1 atom types, got 2"):
        sim.set_property("poissonsRatio", "peratomtype", [0.25, 0.3])
    with pytest.raises(jkrdem.InputError, match="needs 1x1 values"):
        sim.set_property("coefficientFriction", "peratomtypepair", [[0.5, 0.5], [0.5, 0.5]])


def test_a_property_under_both_its_names_is_refused():
    sim = make_sim("model jkr tangential history")            # defines cohesionEnergyDensity
    with pytest.raises(jkrdem.InputError, match="'cohesionEnergySurfaceDensity' is another name "
                                                "of 'cohesionEnergyDensity'"):
        sim.set_property("cohesionEnergySurfaceDensity", "peratomtypepair", [[0.1]])
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[0.2]])   # redefined: fine


def test_soft_particles_warning_is_shown():
    sim = make_sim("model hertz tangential history")
    sim.set_soft_particles(True)
    sim.set_property("youngsModulus", "peratomtype", [1e5])
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    sim.run(0)
    assert any("youngsModulus of type 1 is 100000" in m and "allowed by soft_particles yes" in m
               for m in sim.messages)


def test_a_particle_wider_than_the_box_is_refused_at_the_run():
    """``create_atoms`` makes diameter-1 particles (LAMMPS) that ``set`` resizes, so the
    check waits for the run."""
    sim = make_sim("model hertz tangential history")          # a box 0.1 m wide
    place_pair(sim, 1e-3, 1e-3, gap=1e-4)
    sim.set_attribute(np.array([0]), "diameter", 1e6)
    with pytest.raises(jkrdem.InputError, match="diameter 1e\\+06 is wider than the box"):
        sim.run(0)
    sim.set_attribute(np.array([0]), "diameter", 2e-3)
    sim.run(0)


def test_position_beyond_the_image_range_is_refused():
    sim = make_sim("model hertz tangential history", boundary=("p", "p", "f"))
    sim.add_particles([[1e12, 0.0, 0.0]], radius=1e-3, density=2500.0)
    with pytest.raises(jkrdem.InputError, match="particle 1 at x = 1e\\+12 lies 1e\\+13 periodic "
                                                "box lengths away"):
        sim.run(0)
