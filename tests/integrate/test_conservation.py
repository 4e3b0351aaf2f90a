"""Integrator (fix nve/sphere, velocity Verlet) and conservation: momentum of an isolated
colliding cloud, exact free flight under gravity, exact torque-free spin."""
from __future__ import annotations

import numpy as np
import pytest

from jkrdem import Gravity, NVESphere, Simulation

RADIUS = 1e-3
DENSITY = 2500.0
G = 9.81


def materials(sim, cohesion=False):
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.5]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5]])
    if cohesion:
        sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[0.05]])


def cloud(model, cohesion, n=200, phi=0.3, seed=4):
    """n spheres (radii ±5%) at random positions (overlaps up to 3% of the contact distance
    allowed, so contacts exist from the start) in a periodic cube at volume fraction phi,
    random velocities of 0.1 m/s and random spins."""
    rng = np.random.default_rng(seed)
    r = RADIUS * rng.uniform(0.95, 1.05, n)
    side = (np.sum(4.0 / 3.0 * np.pi * r ** 3) / phi) ** (1.0 / 3.0)
    x = np.empty((n, 3))
    placed = 0
    while placed < n:                            # random sequential addition
        p = rng.uniform(0.0, side, 3)
        d = x[:placed] - p
        d -= np.round(d / side) * side
        if np.all(np.linalg.norm(d, axis=1) >= 0.97 * (r[:placed] + r[placed])):
            x[placed] = p
            placed += 1
    direction = rng.normal(size=(n, 3))
    v = 0.1 * direction / np.linalg.norm(direction, axis=1)[:, None]
    sim = Simulation("si", quiet=True)
    sim.create_box((0, 0, 0), (side, side, side), ntypes=1, boundary=("p", "p", "p"))
    sim.add_particles(x, radius=r, density=DENSITY, v=v, omega=rng.normal(0.0, 100.0, (n, 3)))
    materials(sim, cohesion)
    sim.set_neighbor(0.2 * RADIUS)
    sim.set_pair_model(model)
    sim.add_fix(NVESphere("nve"))
    sim.dt = 1e-6
    return sim


def overlapping_pairs(sim):
    """Number of overlapping pairs (minimum image, brute force)."""
    x, r, side = sim.extract("x"), sim.extract("radius"), sim.box.length
    d = x[:, None, :] - x[None, :, :]
    d -= np.round(d / side) * side
    dist = np.linalg.norm(d, axis=2)
    close = dist < r[:, None] + r[None, :]
    return int((np.count_nonzero(close) - x.shape[0]) // 2)


@pytest.mark.parametrize("model, cohesion", [
    ("model hertz tangential history", False),
    ("model jkr/general tangential history", True),
])
def test_isolated_cloud_conserves_momentum(model, cohesion):
    sim = cloud(model, cohesion)
    m = sim.extract("mass")
    sim.run(0)
    contacts0 = overlapping_pairs(sim)
    p0 = (m[:, None] * sim.extract("v")).sum(axis=0)
    scale = np.sum(m * np.linalg.norm(sim.extract("v"), axis=1))
    v0 = sim.extract("v")
    sim.run(500)
    v = sim.extract("v")
    p = (m[:, None] * v).sum(axis=0)
    # Round-off only: every contact adds F to i and −F to j. Per step the error is ~1e-16 of
    # Σ|F| dt, accumulated over 500 steps (measured ~1e-16 of Σ m|v|; bound 1e-12).
    assert np.all(np.abs(p - p0) <= 1e-12 * scale)
    # not trivial: contacts existed and changed the velocities by far more than the bound
    assert contacts0 > 20
    assert np.max(np.linalg.norm(v - v0, axis=1)) > 0.01
    assert sim.contact_stats()["contacts"] > 0      # and some are still in contact


def test_free_flight_under_gravity_is_exact():
    sim = Simulation("si", quiet=True)
    sim.create_box((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5), ntypes=1, boundary=("f", "f", "f"))
    x0 = np.array([[0.01, 0.02, 0.03], [-0.1, 0.05, 0.2], [0.2, -0.2, -0.1]])
    v0 = np.array([[0.3, -0.2, 1.5], [0.0, 0.0, 0.0], [-1.0, 0.5, -0.5]])
    sim.add_particles(x0, radius=RADIUS, density=DENSITY, v=v0)
    materials(sim)
    sim.set_pair_model("model hertz tangential history")    # a model, but no contacts
    sim.add_fix(NVESphere("nve"))
    sim.add_fix(Gravity("gravity", G, (0.0, 0.0, -1.0)))
    sim.dt = 1e-4
    steps = 1000
    sim.run(steps)
    t = steps * sim.dt
    g = np.array([0.0, 0.0, -G])
    x_theory = x0 + v0 * t + 0.5 * g * t ** 2
    v_theory = v0 + g * t
    # Velocity Verlet integrates a constant force exactly; what remains is the rounding of
    # 1000 position/velocity updates, ~1e-16 each: 1e-12 relative to the size of the terms.
    scale_x = np.abs(x0) + np.abs(v0) * t + 0.5 * G * t ** 2
    scale_v = np.abs(v0) + G * t
    assert np.all(np.abs(sim.extract("x") - x_theory) <= 1e-12 * scale_x)
    assert np.all(np.abs(sim.extract("v") - v_theory) <= 1e-12 * scale_v)
    # the displacement is large enough that an integrator error of O(dt) would show
    assert np.all(np.abs(sim.extract("x") - x0)[:, 2] > 0.01)
    assert np.all(sim.extract("omega") == 0.0)


def test_torque_free_spin_is_kept_exactly():
    sim = Simulation("si", quiet=True)
    sim.create_box((-0.05, -0.05, -0.05), (0.05, 0.05, 0.05), ntypes=1,
                   boundary=("p", "p", "p"))
    w0 = np.array([[120.0, -35.5, 7.25], [0.0, 0.0, -3.0e3]])
    sim.add_particles([[0.0, 0.0, 0.0], [0.02, 0.02, 0.02]], radius=RADIUS, density=DENSITY,
                      v=[[0.05, 0.0, 0.0], [0.0, -0.02, 0.01]], omega=w0)
    materials(sim)
    sim.set_pair_model("model hertz tangential history")
    sim.add_fix(NVESphere("nve"))
    sim.add_fix(Gravity("gravity", G, (0.0, 0.0, -1.0)))   # a force, but no torque
    sim.dt = 1e-5
    sim.run(300)
    # exact (bitwise): the torque is exactly zero, so ω += 0
    assert np.array_equal(sim.extract("omega"), w0)
    assert np.all(sim.extract("torque") == 0.0)
