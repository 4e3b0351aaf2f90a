import sys
from pathlib import Path

import numpy as np
import pytest

import jkrdem
from jkrdem.io.lammps_data import read_sphere_data

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from workloads import SHIPPED_10K as SHIPPED  # noqa: E402


def _sim(*lines):
    sim = jkrdem.Simulation(quiet=True)
    for line in lines:
        sim.command(line)
    return sim


def test_lattice_fills_a_region_and_displace_jitters():
    sim = _sim("boundary p p f", "region box block 0 0.01 0 0.01 0 0.02 units box",
               "create_box 1 box", "lattice sc 0.002 origin 0.5 0.5 0.5",
               "region low block 0 0.01 0 0.01 0 0.006 units box", "create_atoms 1 region low")
    x = sim.extract("x")
    assert x.shape == (5 * 5 * 3, 3)
    assert np.allclose(np.unique(x[:, 2]), [0.001, 0.003, 0.005])
    before = x.copy()
    sim.command("displace_atoms all random 0.0001 0.0001 0.0001 7 units box")
    d = sim.extract("x") - before
    assert np.all(np.abs(d) <= 0.0001) and np.std(d) > 0.00003
    with pytest.raises(jkrdem.InputError, match="positive integer"):
        sim.command("displace_atoms all random 0.1 0.1 0.1 0")


def test_create_atoms_box_and_sphere_region():
    sim = _sim("region box block 0 1 0 1 0 1 units box", "create_box 1 box",
               "lattice sc 0.25", "create_atoms 1 box")
    assert sim.state.n == 64
    sim2 = _sim("region box block -1 1 -1 1 -1 1 units box", "create_box 1 box",
                "region ball sphere 0 0 0 0.55 units box", "lattice sc 0.5",
                "create_atoms 1 region ball")
    assert sim2.state.n == 7       # centre + 6 face neighbours at distance 0.5


@pytest.mark.skipif(not SHIPPED.exists(), reason="shared/bench data not beside the checkout")
def test_read_data_gives_the_same_particles_as_the_file():
    sim = _sim("boundary p p f", f"read_data {SHIPPED}")
    d = read_sphere_data(SHIPPED)
    assert np.array_equal(sim.extract("x"), d.x) and np.array_equal(sim.extract("v"), d.v)
    assert np.array_equal(sim.extract("radius"), d.radius) and sim.box.boundary == ("p", "p", "f")


def test_fix_move_linear_prescribes_the_motion():
    sim = _sim("boundary f f f", "region box block -1 1 -1 1 -1 1 units box", "create_box 1 box",
               "create_atoms 1 single 0 0 0 units box", "group mover id 1",
               "fix m1 all property/global youngsModulus peratomtype 1e7",
               "fix m2 all property/global poissonsRatio peratomtype 0.25",
               "fix move mover move linear 0.5 NULL 0", "fix g all gravity 9.81 vector 0 0 -1",
               "timestep 0.01", "run 10")
    x, v = sim.extract("x")[0], sim.extract("v")[0]
    assert x[0] == pytest.approx(0.05) and x[2] == 0.0 and v[0] == 0.5
    assert x[1] == 0.0                      # NULL: free, but no integrator acts on it here
    assert any(m.startswith("Loop time of") for m in sim.messages)


def test_units_notes_say_what_lammps_would_do_and_only_where_lengths_are_read():
    # issue 12: "jkrdem has no lattice" was printed under 'lattice sc' (the main example)
    sim = _sim("region box block 0 0.01 0 0.01 0 0.01 units box", "create_box 1 box",
               "lattice sc 0.002", "create_atoms 1 box")
    assert not [m for m in sim.messages if "lattice spacings" in m or "no lattice" in m]
    sim.command("region r block 0 0.004 0 0.004 0 0.004")
    notes = [m for m in sim.messages if m.startswith("note: 'region' with no 'units box'")]
    assert len(notes) == 1 and "spacings of the lattice (a = 0.002)" in notes[0]
    bare = _sim("region box block 0 0.01 0 0.01 0 0.01")
    assert any("with no 'lattice' defined, refuse them" in m for m in bare.messages)
