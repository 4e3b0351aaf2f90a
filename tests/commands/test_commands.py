"""Each command lands on the Python API call it stands for."""
import numpy as np
import pytest

from jkrdem import Gravity, InputError, NVESphere, PlaneWall, Simulation, parse_model
from jkrdem.commands import COMMANDS, split_line
from jkrdem.core.region import Block, Cylinder, Sphere


def sim_after(*lines, units="si"):
    sim = Simulation(units=units, quiet=True)
    for line in lines:
        sim.command(line)
    return sim


BOX = ("region reg block 0 1 0 1 0 1 units box", "create_box 2 reg")
FOUR = BOX + tuple(f"create_atoms {t} single {x} 0.5 0.5 units box"
                   for t, x in ((1, 0.1), (1, 0.3), (2, 0.6), (2, 0.9)))


def test_split_line_comments_and_quotes():
    assert split_line("fix  m1 all   gravity 9.81 # vector 0 0 -1") == ["fix", "m1", "all",
                                                                     "gravity", "9.81"]
    # LAMMPS groups words by a quote only at the start of a word
    assert split_line('print "a # b"  \'c d\' e"f g"') == ["print", "a # b", "c d", 'e"f', 'g"']
    assert split_line("   # only a comment") == [] and split_line("") == []
    sim = Simulation(quiet=True)
    sim.command("# nothing")
    sim.command("   ")
    assert sim.messages == []


def test_regions_contain_and_bound():
    b = Block((0, 0, 0), (1, 2, 3))
    pts = np.array([[0.5, 1, 1], [1, 2, 3], [1.01, 1, 1], [0.5, -0.1, 1]])
    assert b.contains(pts).tolist() == [True, True, False, False]
    s = Sphere((1, 1, 1), 0.5)
    assert s.contains([[1, 1, 1.5], [1, 1.4, 1.4], [1.3, 1.3, 1.0]]).tolist() == [True, False, True]
    lo, hi = s.bounds()
    assert lo.tolist() == [0.5, 0.5, 0.5] and hi.tolist() == [1.5, 1.5, 1.5]
    c = Cylinder("y", 1.0, 2.0, 0.5, -1.0, 1.0)          # axis y at x = 1, z = 2
    assert c.contains([[1.4, 0.0, 2.0], [1.0, 1.5, 2.0], [1.0, 0.0, 2.6]]).tolist() == [
        True, False, False]
    lo, hi = c.bounds()
    assert lo.tolist() == [0.5, -1.0, 1.5] and hi.tolist() == [1.5, 1.0, 2.5]
    with pytest.raises(InputError):
        Sphere((0, 0, 0), 0.0)


def test_region_commands_and_create_box_from_cylinder():
    sim = sim_after("boundary p p f", "region c cylinder z 0.1 0.2 0.05 0.0 0.3",
                    "region s sphere 0 0 0 1 units box", "create_box 1 c")
    assert sim.regions["c"] == Cylinder("z", 0.1, 0.2, 0.05, 0.0, 0.3)
    assert sim.regions["s"] == Sphere((0, 0, 0), 1.0)
    assert np.allclose(sim.box.lo, [0.05, 0.15, 0.0]) and np.allclose(sim.box.hi, [0.15, 0.25, 0.3])
    assert sim.box.boundary == ("p", "p", "f") and sim.ntypes == 1
    lattice = [m for m in sim.messages if "lattice" in m]
    assert len(lattice) == 1 and lattice[0].startswith("note: 'region' with no 'units box'")


def test_compatibility_commands_note_once():
    sim = sim_after("atom_style granular", "atom_style sphere", "atom_modify map array",
                    "newton off", "newton off off", "communicate single vel yes",
                    "comm_modify vel yes", "processors * * 1", "processors 1 1 1",
                    "neigh_modify delay 0 every 1 check yes", "neigh_modify delay 0")
    assert sim.messages == [
        "note: 'atom_modify map' has no effect in jkrdem (particles are always found by id)",
        "note: 'newton' has no effect in jkrdem (single process: every contact is computed once "
        "and acts on both particles)",
        "note: 'communicate' has no effect in jkrdem (single process; ghost velocities are "
        "always available)",
        "note: 'comm_modify' has no effect in jkrdem (single process; ghost velocities are "
        "always available)",
        "note: 'processors' has no effect on one process (it sets the grid of subdomains of an "
        "mpiexec -n N run)",
    ]


def test_neigh_modify_sets_the_rebuild_schedule_and_survives_neighbor():
    sim = sim_after("neigh_modify delay 2 every 3 check no", "neighbor 0.001 bin")
    assert (sim.neighbor.every, sim.neighbor.delay, sim.neighbor.check) == (3, 2, False)
    sim.command("neigh_modify page 100000 one 2000")
    assert sim.messages[-1] == ("note: neigh_modify one, page has no effect in jkrdem (one "
                                "process, lists sized automatically)")


def test_units_neighbor_timestep_soft_particles():
    sim = sim_after("units cgs", "neighbor 0.25 bin", "timestep 2.5e-6", "soft_particles yes",
                    units="si")
    assert sim.units.name == "cgs" and sim.neighbor.skin == 0.25 and sim.dt == 2.5e-6
    assert sim.materials.soft_particles is True
    sim.command("soft_particles no")
    assert sim.materials.soft_particles is False


def test_create_atoms_defaults_and_set():
    sim = sim_after(*FOUR)
    assert sim.extract("radius").tolist() == [0.5] * 4
    assert sim.extract("density").tolist() == [1.0] * 4
    assert sim.extract("type").tolist() == [1, 1, 2, 2]
    sim.command("set type 2 diameter 0.1 density 3000 vz -1.5 omegax 2 type 1")
    sim.command("set atom 1 x 0.2 vy 0.25")
    sim.command("set atom 1*2 omegaz 4")
    r = sim.extract("radius")
    assert r.tolist() == [0.5, 0.5, 0.05, 0.05]
    assert sim.extract("mass")[2] == pytest.approx(3000 * 4 / 3 * np.pi * 0.05 ** 3, rel=1e-14)
    assert sim.extract("v")[:, 2].tolist() == [0, 0, -1.5, -1.5]
    assert sim.extract("x")[0].tolist() == [0.2, 0.5, 0.5]
    assert sim.extract("omega").tolist() == [[0, 0, 4], [0, 0, 4], [2, 0, 0], [2, 0, 0]]
    assert sim.extract("type").tolist() == [1, 1, 1, 1]
    note = [m for m in sim.messages if "create_atoms gives" in m]
    assert note == ["note: create_atoms gives the LAMMPS defaults diameter 1 and density 1; "
                    "change them with 'set'"]


def test_groups_by_type_id_ranges_and_region():
    sim = sim_after(*FOUR, "group heavy type 2", "group ends id 1 4", "group mid id 2:3",
                    "region left block 0 0.5 0 1 0 1 units box", "group left region left")
    assert sim.group_rows("heavy").tolist() == sim.state.index_of([3, 4]).tolist()
    ids = sim.state.id
    assert sorted(ids[sim.group_rows("ends")].tolist()) == [1, 4]
    assert sorted(ids[sim.group_rows("mid")].tolist()) == [2, 3]
    assert sorted(ids[sim.group_rows("left")].tolist()) == [1, 2]
    sim.command("set group heavy density 10")
    assert sim.extract("density").tolist() == [1, 1, 10, 10]


def test_velocity_set_null_sum_and_zero_linear():
    sim = sim_after(*FOUR, "group heavy type 2", "velocity all set 1 2 3 units box",
                    "velocity heavy set NULL -2 NULL units box",
                    "velocity heavy set 1 NULL NULL sum yes units box")
    assert sim.extract("v").tolist() == [[1, 2, 3], [1, 2, 3], [2, -2, 3], [2, -2, 3]]
    sim.command("set atom 4 density 3")       # masses 1:1:1:3 (x the same volume)
    sim.command("velocity all zero linear")
    v, m = sim.extract("v"), sim.extract("mass")
    assert np.allclose((m[:, None] * v).sum(axis=0), 0.0, atol=1e-12)
    assert np.allclose(v[0] - v[3], [-1, 4, 0])


def test_fixes_land_on_the_api():
    sim = sim_after(*BOX, "group g type 1", "fix integr g nve/sphere",
                    "fix gravi all gravity 9.81 vector 0.0 0.0 -2.0",
                    "fix w all wall/gran model hertz tangential history primitive type 2 "
                    "yplane 0.25")
    nve, grav, wall = sim.fixes["integr"], sim.fixes["gravi"], sim.fixes["w"]
    assert isinstance(nve, NVESphere) and nve.group == "g"
    assert isinstance(grav, Gravity) and grav.acceleration.tolist() == [0.0, 0.0, -9.81]
    assert isinstance(wall, PlaneWall)
    assert (wall.plane, wall.axis, wall.position, wall.material_type) == ("yplane", 1, 0.25, 2)
    assert wall.model == parse_model("model hertz tangential history")
    sim.command("unfix gravi")
    assert list(sim.fixes) == ["integr", "w"]


def test_property_global_and_pair_style():
    sim = sim_after(*BOX, "fix m1 all property/global youngsModulus peratomtype 1e7 2e7",
                    "fix m3 all property/global coefficientRestitution peratomtypepair 2 "
                    "0.5 0.4 0.4 0.3",
                    "fix m5 all property/global characteristicVelocity scalar 2.",
                    "pair_style gran model jkr tangential no_history settings "
                    "tangential_damping off", "pair_coeff * *")
    assert sim.materials.per_type("youngsModulus", 2).tolist() == [1e7, 2e7]
    assert sim.materials.per_pair("coefficientRestitution", 2).tolist() == [[0.5, 0.4],
                                                                           [0.4, 0.3]]
    assert sim.materials.scalar("characteristicVelocity") == 2.0
    assert sim.pair.model == parse_model("model jkr tangential no_history tangential_damping off")
    sim.command("unfix m5")
    assert sim.messages[-1] == ("note: unfix m5: material property 'characteristicVelocity' "
                                "stays defined (jkrdem keeps material properties once set)")


def test_run_upto_counts_from_the_current_step():
    sim = sim_after(*BOX, "fix integr all nve/sphere", "create_atoms 1 single 0.5 0.5 0.5",
                    "set atom 1 diameter 0.1",
                    "velocity all set 0.1 0 0", "timestep 0.01", "run 3", "run 10 upto")
    assert sim.step == 10
    assert sim.extract("x")[0, 0] == pytest.approx(0.5 + 0.1 * 0.1, rel=1e-12)
    with pytest.raises(InputError, match="at step 10 already"):
        sim.command("run 5 upto")
    notes = [m for m in sim.messages if "lattice" in m]
    assert [n.split(" with")[0] for n in notes] == ["note: 'create_atoms'", "note: 'velocity'"]


def test_the_core_commands_are_registered():
    core = {"units", "atom_style", "atom_modify", "newton", "communicate", "comm_modify",
            "processors", "neigh_modify", "boundary", "region", "create_box", "neighbor",
            "soft_particles", "timestep", "run", "create_atoms", "group", "set", "velocity", "fix",
            "unfix", "pair_style", "pair_coeff"}
    assert core <= set(COMMANDS)
    assert all(callable(f) and f.__name__.startswith("cmd_") for f in COMMANDS.values())
