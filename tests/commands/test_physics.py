"""Whole scripts through Simulation.command, checked against LIGGGHTS' number and Hertz theory."""
import math

import numpy as np
import pytest

from jkrdem import Simulation

HEADER = """
units           si
atom_style      granular
atom_modify     map array
boundary        {boundary}
newton          off
communicate     single vel yes
processors      * * 1
region          reg block -0.01 0.01 -0.01 0.01 {zlo} 0.01 units box
create_box      1 reg
neighbor        0.001 bin
neigh_modify    delay 0
fix m1 all property/global youngsModulus peratomtype 1.e7
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 {e}
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style      gran model hertz tangential history   # LIGGGHTS-PUBLIC spelling
pair_coeff      * *
"""


def run_script(text: str) -> Simulation:
    sim = Simulation(units="si", quiet=True)
    for line in text.splitlines():
        sim.command(line)
    return sim


def test_two_particle_head_on_matches_liggghts():
    sim = run_script(HEADER.format(boundary="f f f", zlo=-0.01, e=0.5) + """
timestep        1e-7
fix             integr all nve/sphere
create_atoms    1 single -0.001005 0 0 units box
create_atoms    1 single  0.001005 0 0 units box
set             type 1 diameter 0.002 density 2500
group           left id 1
group           right id 2
velocity        left set 0.05 0 0 units box
velocity        right set -0.05 NULL NULL units box
run             0
""")
    assert np.array_equal(sim.extract("f"), np.zeros((2, 3)))   # 10 µm apart: no contact yet
    assert sim.extract("mass")[0] == pytest.approx(2500 * 4 / 3 * math.pi * 1e-9, rel=1e-14)
    sim.command("run 6000")
    v = sim.extract("v")
    assert abs(v[0, 0] - (-0.024999251994042758)) < 1e-12
    assert abs(v[1, 0] - 0.024999251994042758) < 1e-12
    assert np.all(v[:, 1:] == 0.0)
    sim.command("run 6500 upto")
    assert sim.step == 6500


def test_sphere_settles_on_primitive_wall_at_hertz_deflection():
    r, rho, g, E, nu = 1e-3, 2500.0, 9.81, 1e7, 0.25
    sim = run_script(HEADER.format(boundary="p p f", zlo=0.0, e=0.3) + """
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix integr all nve/sphere
timestep 1e-6
create_atoms 1 single 0.0 0.0 0.0015 units box
set atom 1 diameter 0.002 density 2500
run 40000
""")
    m = rho * 4 / 3 * math.pi * r ** 3
    assert sim.extract("mass")[0] == pytest.approx(m, rel=1e-14)
    e_star = 1.0 / (2 * (1 - nu ** 2) / E)          # particle and wall of the same type
    delta = (3 * m * g / (4 * e_star * math.sqrt(r))) ** (2 / 3)
    overlap = r - sim.extract("x")[0, 2]
    assert overlap == pytest.approx(delta, rel=0.01)
    assert abs(sim.extract("f")[0, 2]) < 1e-3 * m * g
    assert abs(sim.extract("v")[0, 2]) < 1e-6
