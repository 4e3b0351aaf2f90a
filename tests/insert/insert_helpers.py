"""Shared set-up of the insertion tests: a box, the materials a pair style needs, a stand-in
insertion face (a Fix with ``.mesh.vertices``, as fix mesh/surface has) and a brute-force
overlap count written independently of the engine's cell grid."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

import jkrdem
from jkrdem.integrate.fixes import Fix

MATERIALS = [
    "fix m1 all property/global youngsModulus peratomtype 1e7 1e7",
    "fix m2 all property/global poissonsRatio peratomtype 0.25 0.25",
    "fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5",
    "fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5",
]


def commands(sim, text: str) -> None:
    for line in text.strip().splitlines():
        sim.command(line.strip())


def box_sim(boundary="p p f", hi=(0.02, 0.02, 0.04), ntypes=2) -> jkrdem.Simulation:
    sim = jkrdem.Simulation(units="si", quiet=True)
    commands(sim, f"""
        units si
        boundary {boundary}
        region box block 0 {hi[0]} 0 {hi[1]} 0 {hi[2]} units box
        create_box {ntypes} box
        timestep 1e-6
    """)
    return sim


class FaceStub(Fix):
    """What insert/stream needs of a mesh fix: ``.mesh.vertices`` (ntri, 3, 3)."""

    def __init__(self, id, vertices):
        super().__init__(id)
        self.mesh = SimpleNamespace(vertices=np.asarray(vertices, dtype=np.float64))


def square(z, lo=0.0, hi=0.02):
    """Two triangles covering [lo, hi]^2 at height z."""
    a, b, c, d = (lo, lo, z), (hi, lo, z), (hi, hi, z), (lo, hi, z)
    return [[a, b, c], [a, c, d]]


def count_overlaps(x, r, box, tol=1e-12) -> int:
    """Pairs i < j closer than r_i + r_j (minimum image on periodic axes), by brute force over
    all pairs."""
    x = np.asarray(x)
    length = box.hi - box.lo
    bad = 0
    for s in range(0, len(x), 512):
        d2 = np.zeros((min(512, len(x) - s), len(x)))
        for a in range(3):
            d = x[s:s + 512, None, a] - x[None, :, a]
            if box.periodic[a]:
                d -= length[a] * np.rint(d / length[a])
            d2 += d * d
        reach = (r[s:s + 512, None] + r[None, :]) * (1 - tol)
        i, j = np.nonzero(d2 < reach * reach)
        bad += int(np.sum(i + s < j))
    return bad
