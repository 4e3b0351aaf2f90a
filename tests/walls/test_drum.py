"""Rotating drum (mesh walls + ``move/mesh rotate``): the wall velocity enters the contacts,
and the force on the mesh carries the bed's weight.

1. A sphere at rest at the bottom of a drum that starts turning is dragged along by the wall:
   first it slips, accelerated by μ m g; the friction impulse J gives v = J/m and ω r = 5J/(2m),
   so the contact point catches up with the wall when the centre moves at 2/7 of the wall
   speed, and from then on it rolls with the wall. Without the wall velocity in v_c the sphere
   would not move at all. Tolerances 2 %: the normal force rings at the start.
2. A settled bed in a slowly turning drum: the vertical force on the mesh (``mesh/surface/stress``
   total) equals the bed's weight within 1 % (acceptance bound) once the kinetic energy has
   decayed; averaged over 500 steps.
"""
from __future__ import annotations

import math

import numpy as np

from helpers import RHO, make_sim

import jkrdem
from jkrdem.walls import shapes
from jkrdem.walls.mesh import MeshSurface, TriangleMesh
from jkrdem.walls.mesh_wall import MeshWall
from jkrdem.walls.motion import MoveMesh

R_DRUM = 0.05
G = 9.81


def drum_sim(model="model hertz tangential history", mu=0.5, e=0.3, period=2 * math.pi):
    sim = make_sim(model, mu=mu, e=e, lo=(-0.06, -0.02, -0.06), hi=(0.06, 0.02, 0.06))
    tris = shapes.drum(R_DRUM, -0.01, 0.01, 61, 2, axis="y")    # odd: a flat facet at the bottom
    mesh = TriangleMesh(tris, 1)
    drum = sim.add_fix(MeshSurface("drum", mesh, stress=True))
    sim.add_fix(MeshWall("w", model, ["drum"]))
    sim.add_fix(MoveMesh("spin", "drum", mesh, "rotate", origin=(0, 0, 0), axis=(0, 1, 0),
                         period=period))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", G, (0, 0, -1)))
    return sim, drum


def test_wall_velocity_drags_a_resting_sphere():
    r = 2e-3
    omega = 1.0
    sim, _ = drum_sim(period=2 * math.pi / omega)
    # the 61-gon's bottom facet is horizontal, R cos(π/61) below the axis; start at the Hertz
    # overlap of the sphere's weight
    from helpers import e_star
    facet = R_DRUM * math.cos(math.pi / 61)
    weight = 4 / 3 * math.pi * r ** 3 * RHO * G
    overlap = (weight / (4 / 3 * e_star() * math.sqrt(r))) ** (2 / 3)
    sim.add_particles([[0.0, 0.0, -(facet - r + overlap)]], radius=r, density=RHO)
    bottom = facet
    sim.dt = 2e-6
    wall_speed = omega * bottom       # at the bottom the wall moves along −x
    # slipping: the wall drags the sphere with the full Coulomb force μ m g
    sim.run(200)
    v_a, t_a = sim.extract("v")[0][0], sim.time
    sim.run(600)
    accel = (sim.extract("v")[0][0] - v_a) / (sim.time - t_a)
    assert -accel == np1(0.5 * G, 0.02)
    # the contact point catches up with the wall after V/(7/2 μ g) ≈ 2.9 ms, then it rolls
    sim.run(3000)
    x0 = sim.extract("x")[0].copy()
    t0 = sim.time
    sim.run(500)
    vmean = (sim.extract("x")[0] - x0) / (sim.time - t0)
    v = sim.extract("v")[0]
    assert vmean[0] / -wall_speed == np1(2.0 / 7.0, 0.02)
    assert abs(v[1]) < 1e-9


def np1(value, rel):
    import pytest
    return pytest.approx(value, rel=rel)


def test_mesh_force_equals_bed_weight():
    r = 2.5e-3
    sim, drum = drum_sim(period=40.0)
    # a loose lattice in the lower half of the drum, away from the walls
    g = np.arange(-0.04, 0.0401, 2.2 * r)
    pts = np.array([(x, y, z) for x in g for y in (-0.005, 0.0, 0.005) for z in g
                    if x * x + z * z < (R_DRUM - 1.5 * r) ** 2 and z < 0.0])
    sim.add_particles(pts, radius=r, density=RHO)
    sim.dt = 2e-5
    sim.run(25000)                    # 0.5 s: settled (checked below through the KE)
    weight = float(sim.extract("mass").sum()) * G
    fz = []
    for _ in range(10):
        sim.run(50)
        fz.append(drum.compute_vector(sim)[2])
    ke = 0.5 * float((sim.extract("mass") * (sim.extract("v") ** 2).sum(axis=1)).sum())
    assert ke < 1e-4 * weight * R_DRUM          # kinetic energy small against m g R
    assert -np.mean(fz) == np1(weight, 0.01)
