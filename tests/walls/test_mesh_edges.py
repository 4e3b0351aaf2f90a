"""Sliding across the edges and vertices of a flat tessellated mesh: one surface, one contact.

The sphere is driven at constant velocity and constant overlap (``fix move``) along an edge line
and along a diagonal through vertices. On a flat surface the exact normal force is constant
and the tangential spring saturates at μ F_n; a double-counted edge would double the force and a
lost history would reset the spring, each a jump of order one. Bound: 1e-6 relative (rounding
of the closest point near an edge is ~1e-16 of the radius, amplified by the Hertz exponent).
"""
from __future__ import annotations

import numpy as np
import pytest

from helpers import RHO, make_sim

from jkrdem.integrate.fixes import Fix, MoveLinear
from jkrdem.walls import shapes
from jkrdem.walls.mesh import MeshSurface, TriangleMesh
from jkrdem.walls.mesh_wall import MeshWall

R = 1e-3


class Recorder(Fix):
    """Force on particle 0 and the mesh wall's contact count after every step."""

    def __init__(self, wall):
        super().__init__("rec")
        self.wall = wall
        self.forces, self.counts = [], []

    def end_of_step(self, sim):
        self.forces.append(sim.state.f[0].copy())
        self.counts.append(self.wall.contact_count())


@pytest.mark.parametrize("direction", [(1.0, 0.0), (1.0, 1.0)], ids=["along-edges", "through-vertices"])
def test_flat_mesh_force_is_continuous(direction):
    cell = 0.4 * R                      # many edges and vertices under one contact path
    n = 20
    tris = shapes.rectangle((-n * cell / 2, -n * cell / 2, 0.0), (n * cell, 0, 0),
                            (0, n * cell, 0), n, n, alternate=True)
    sim = make_sim("model hertz tangential history", mu=0.3, e=0.5)
    sim.add_fix(MeshSurface("m", TriangleMesh(tris, 1)))
    wall = sim.add_fix(MeshWall("w", "model hertz tangential history", ["m"]))
    d = np.array([direction[0], direction[1], 0.0])
    d /= np.linalg.norm(d)
    speed = 0.02
    # start on a grid line (and on a vertex for the diagonal), overlap 1e-6
    start = np.array([-3 * cell, -3 * cell if direction[1] else 0.0, R - 1e-6])
    sim.add_particles([start], radius=R, density=RHO)
    sim.add_fix(MoveLinear("move", tuple(speed * d)))
    rec = sim.add_fix(Recorder(wall))
    sim.dt = 1e-6
    steps = int(6 * cell / (speed * sim.dt))          # crosses ~6 cells (12+ edges)
    sim.run(steps)
    f = np.array(rec.forces)
    assert set(rec.counts) == {1}
    fz = f[:, 2]
    assert np.abs(fz - fz[0]).max() / fz[0] < 1e-6
    ft = np.linalg.norm(f[:, :2], axis=1)
    settled = ft[20:]                   # the spring saturates within a few steps
    assert np.abs(settled - 0.3 * fz[20:]).max() / settled.max() < 1e-6
