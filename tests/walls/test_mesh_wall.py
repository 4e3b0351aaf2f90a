"""Mesh walls against the primitive plane and against rigid-body theory (issue 5).

Tolerances: the tilted mesh and the primitive plane compute the same contact in rotated
coordinates, so they agree to rounding (1e-10 relative leaves four orders of magnitude for the
rotated inputs); slope accelerations are compared with the closed form over a time long
against the contact's oscillation period, within 1 % (the acceptance bound).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import RHO, make_sim

import jkrdem
from jkrdem.walls import shapes
from jkrdem.walls.mesh import MeshSurface, TriangleMesh
from jkrdem.walls.mesh_wall import MeshWall
from jkrdem.walls.primitive import PlaneWall

R = 1e-3
G = 9.81


def _rot_y(deg):
    t = math.radians(deg)
    return np.array([[math.cos(t), 0.0, math.sin(t)], [0.0, 1.0, 0.0],
                     [-math.sin(t), 0.0, math.cos(t)]])


def mesh_sim(model, tris, *, mu=0.5, e=0.5, gravity=None, **kw):
    model = f"model {model}"
    sim = make_sim(model, mu=mu, e=e, **kw)
    sim.add_fix(MeshSurface("m", TriangleMesh(tris, 1)))
    sim.add_fix(MeshWall("w", model, ["m"]))
    sim.add_fix(jkrdem.NVESphere("nve"))
    if gravity is not None:
        sim.add_fix(jkrdem.Gravity("g", G, gravity))
    return sim


def tilted_plane(theta, n=8, half=0.02):
    """Plane z = 0 made of 2 n² triangles, rotated by θ about y (normal (sin θ, 0, cos θ))."""
    flat = shapes.rectangle((-half, -half, 0.0), (2 * half, 0, 0), (0, 2 * half, 0), n, n,
                            alternate=True)
    return flat @ _rot_y(theta).T


@pytest.mark.parametrize("model", ["hertz", "jkr/general"])
def test_tilted_mesh_equals_primitive_plane(model):
    """Same sphere, same start in the plane's frame: mesh tilted by 25° vs zplane with gravity
    tilted by −25°; forces (rotated back) agree to 1e-10 of their size over 3000 steps."""
    theta = 25.0
    rot = _rot_y(theta)
    g_dir = np.array([0.0, 0.0, -1.0])
    start = np.array([0.0013, 0.0004, R - 2e-7])   # a little overlap, off any vertex
    a = mesh_sim(model, tilted_plane(theta), gravity=g_dir)
    a.add_particles([rot @ start], radius=R, density=RHO)
    b = make_sim(f"model {model}", mu=0.5, e=0.5)
    b.add_fix(PlaneWall("w", f"model {model}", "zplane", 0.0, 1))
    b.add_fix(jkrdem.NVESphere("nve"))
    b.add_fix(jkrdem.Gravity("g", G, rot.T @ g_dir))
    b.add_particles([start], radius=R, density=RHO)
    for sim in (a, b):
        sim.dt = 2e-7
        sim.run(0)
    worst = 0.0
    for _ in range(30):
        a.run(100)
        b.run(100)
        fa = rot.T @ a.extract("f")[0]
        fb = b.extract("f")[0]
        worst = max(worst, np.abs(fa - fb).max() / np.abs(fb).max())
    assert worst < 1e-10, worst


def _slope_run(mu, theta=30.0, steps=20000, dt=2e-7):
    rot = _rot_y(theta)
    sim = mesh_sim("hertz", tilted_plane(theta, n=6, half=0.05), mu=mu, e=0.3,
                   gravity=(0.0, 0.0, -1.0))
    # start at the Hertz equilibrium overlap under m g cos θ, then let the rest settle
    from helpers import e_star as mixed
    e_star = mixed()                      # sphere on a wall of the same material
    weight = 4 / 3 * math.pi * R ** 3 * RHO * G * math.cos(math.radians(theta))
    overlap = (weight / (4 / 3 * e_star * math.sqrt(R))) ** (2 / 3)
    sim.add_particles([rot @ np.array([0.03, 0.0, R - overlap])], radius=R, density=RHO)
    sim.dt = dt
    sim.run(5000)
    down = rot @ np.array([1.0, 0.0, 0.0])           # down-slope unit vector
    normal = rot @ np.array([0.0, 0.0, 1.0])
    v0 = sim.extract("v")[0] @ down
    t0 = sim.time
    sim.run(steps)
    v1 = sim.extract("v")[0] @ down
    w = sim.extract("omega")[0]
    slip = sim.extract("v")[0] + np.cross(w, -R * normal)   # contact point velocity
    return (v1 - v0) / (sim.time - t0), float(np.linalg.norm(slip)), abs(v1)


def test_sliding_below_friction_limit():
    """μ = 0.1 < (2/7) tan 30°: the sphere slips all the way; its centre accelerates at
    g (sin θ − μ cos θ)."""
    theta, mu = 30.0, 0.1
    acc, slip, speed = _slope_run(mu, theta)
    expected = G * (math.sin(math.radians(theta)) - mu * math.cos(math.radians(theta)))
    assert acc == pytest.approx(expected, rel=0.01)
    assert slip > 0.1 * speed


def test_no_sliding_above_friction_limit():
    """μ = 0.8 > tan 30°: the contact point does not slip (the sphere rolls, a = 5/7 g sin θ)."""
    theta, mu = 30.0, 0.8
    acc, slip, speed = _slope_run(mu, theta)
    assert acc == pytest.approx(5.0 / 7.0 * G * math.sin(math.radians(theta)), rel=0.01)
    assert slip < 1e-3 * speed
