"""JKR particle–wall pull-off (``jkr/general``): the maximum tension under displacement control
is F_c = 1.5 π w R* with R* = r_i (spec §0, §4), for a primitive plane, a mesh and a primitive
cylinder wall (large radius: the wall still uses R* = r_i, as the spec states).

The sphere is held by ``fix move`` (displacement control) and pulled off at 1 mm/s with
Δt = 1e-7 s: 1e-10 m per step against δ_c ≈ 2.4e-6 m, and F(δ) is flat at its maximum, so the
sampled maximum is within ~1e-6 of the true one; the 0.5 % bound is the acceptance bound.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import GAMMA, RHO, make_sim

from jkrdem.integrate.fixes import Fix, MoveLinear
from jkrdem.walls import shapes
from jkrdem.walls.mesh import MeshSurface, TriangleMesh
from jkrdem.walls.mesh_wall import MeshWall
from jkrdem.walls.primitive import CylinderWall, PlaneWall

R = 1e-3
MODEL = "model jkr/general"


class TensionRecorder(Fix):
    def __init__(self):
        super().__init__("rec")
        self.fz = []

    def end_of_step(self, sim):
        self.fz.append(float(sim.state.f[0, 2]))


def _wall(kind):
    if kind == "plane":
        return [PlaneWall("w", MODEL, "zplane", 0.0, 1)]
    if kind == "mesh":
        tris = shapes.rectangle((-0.004, -0.004, 0.0), (0.008, 0, 0), (0, 0.008, 0), 7, 7)
        return [MeshSurface("m", TriangleMesh(tris, 1)), MeshWall("w", MODEL, ["m"])]
    # cylinder along x of radius 0.04 around (y, z) = (0, 0.04): its lowest line is z = 0
    return [CylinderWall("w", MODEL, "xcylinder", 0.04, 0.0, 0.04, 1)]


@pytest.mark.parametrize("kind", ["plane", "mesh", "cylinder"])
def test_wall_pulloff_force(kind):
    sim = make_sim(MODEL, e=0.5)
    for fix in _wall(kind):
        sim.add_fix(fix)
    sim.add_particles([[0.0003, 0.0002, R - 1e-7]], radius=R, density=RHO)
    sim.add_fix(MoveLinear("pull", (0.0, 0.0, 1e-3)))
    rec = sim.add_fix(TensionRecorder())
    sim.dt = 1e-7
    sim.run(40000)                                  # 4 µm: beyond δ_c, the contact breaks
    fz = np.array(rec.fz)
    w = 2 * GAMMA
    fc = 1.5 * math.pi * w * R
    tension = -fz.min()                             # the wall pulls the sphere down
    assert tension == pytest.approx(fc, rel=0.005)
    assert fz[-1] == 0.0                            # broken by the end
