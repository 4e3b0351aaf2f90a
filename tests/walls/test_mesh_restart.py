"""Restart round trip with a turning mesh: mesh position, motion clock, particle–triangle
contact history (per-atom slots) and the pair history all come back, so ``run 2N`` equals
``run N; write_restart; read_restart (fresh Simulation, fixes declared again); run N`` bit
for bit (one thread, so the summation order is the same)."""
from __future__ import annotations

import numpy as np

from jkrdem import Simulation
from jkrdem.io.restart import read_restart, write_restart

SCRIPT_SETUP = """
units si
atom_style granular
boundary f f f
region box block -0.06 0.06 -0.02 0.02 -0.06 0.06 units box
create_box 1 box
fix m1 all property/global youngsModulus peratomtype 1e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 0.05
pair_style gran model jkr/general tangential history
pair_coeff * *
timestep 2e-5
"""
FIXES = """
fix drum all mesh/surface/stress file {stl} type 1
fix wall all wall/gran model jkr/general tangential history mesh n_meshes 1 meshes drum
fix spin all move/mesh mesh drum rotate origin 0 0 0 axis 0 1 0 period 0.5
fix nve all nve/sphere
fix g all gravity 9.81 vector 0 0 -1
"""


def _commands(sim, text):
    for line in text.strip().splitlines():
        sim.command(line)


def _fresh(stl, with_particles=True):
    sim = Simulation(quiet=True)
    sim.threads = 1
    _commands(sim, SCRIPT_SETUP)
    if with_particles:
        g = np.arange(-0.045, 0.0451, 0.0052)     # a layer just above the drum's bottom
        pts = [(x, 0.0, z) for x in g for z in g if x * x + z * z < 0.0455 ** 2 and z < -0.03]
        sim.add_particles(pts, radius=0.0025, density=2500.0)
    _commands(sim, FIXES.format(stl=stl))
    return sim


def test_turning_drum_restart_is_bit_identical(tmp_path):
    from jkrdem.io.stl import write_stl
    from jkrdem.walls import shapes
    stl = tmp_path / "drum.stl"
    write_stl(stl, shapes.drum(0.05, -0.01, 0.01, 48, 2, axis="y"), name="drum")
    a = _fresh(stl)
    a.run(1600)
    ref = {k: a.extract(k) for k in ("x", "v", "omega", "f", "torque")}
    ref_force = a.fixes["drum"].compute_vector(a)

    b = _fresh(stl)
    b.run(800)
    write_restart(b, tmp_path / "r.h5")
    c = Simulation(quiet=True)
    c.threads = 1
    read_restart(c, tmp_path / "r.h5")
    _commands(c, FIXES.format(stl=stl))
    c.run(800)
    for k, value in ref.items():
        assert np.array_equal(c.extract(k), value), k
    assert np.array_equal(c.fixes["drum"].compute_vector(c), ref_force)
    assert np.array_equal(c.fixes["drum"].mesh.vertices, a.fixes["drum"].mesh.vertices)
    assert a.fixes["wall"].contact_count() >= 3          # the bed really touches the drum
