"""Set-up shared by the cases: one material (E = 10 MPa, ν = 0.25, ρ = 2500 kg/m³, the test
suite's), a pair on the x axis or a sphere above a plane wall, driven through the public API.
The cases keep to a few model strings so that ``--quick`` compiles few kernels."""
from __future__ import annotations

import math

import numpy as np

import jkrdem
from jkrdem.integrate.fixes import Fix

from .. import theory

E, NU, RHO = 1e7, 0.25, 2500.0
GAMMA = 0.05                       # cohesionEnergyDensity: surface energy of one surface
W = 2 * GAMMA                      # work of adhesion (docs/spec.md §3)
ES = theory.e_star(E, NU, E, NU)   # particle–particle and particle–wall (wall of type 1)
GS = theory.g_star(E, NU, E, NU)
R = 1e-3                           # sphere radius of every case but the coarse bed
MASS = theory.sphere_mass(R, RHO)
INERTIA = 0.4 * MASS * R ** 2

HERTZ = "model hertz tangential history"
JKR = "model jkr tangential history"
JKR_GENERAL = "model jkr/general tangential history"


def make_sim(model: str, *, e: float = 0.5, mu: float = 0.5, gamma: float | None = GAMMA,
             boundary=("f", "f", "f"), lo=(-0.05,) * 3, hi=(0.05,) * 3, skin: float = 2e-4,
             props: dict | None = None) -> jkrdem.Simulation:
    """One particle type; ``props`` adds {name: (kind, value)} properties."""
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box(lo, hi, ntypes=1, boundary=boundary)
    sim.set_property("youngsModulus", "peratomtype", [E])
    sim.set_property("poissonsRatio", "peratomtype", [NU])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[e]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[mu]])
    if gamma is not None:
        sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[gamma]])
    for name, (kind, value) in (props or {}).items():
        sim.set_property(name, kind, value)
    sim.set_pair_model(model)
    sim.set_neighbor(skin)
    return sim


def place_pair(sim, r1: float, r2: float, gap: float, v_rel: float = 0.0):
    """Sphere 1 at the origin, sphere 2 on +x with surface gap ``gap`` (negative: overlap),
    approaching at v_rel with zero total momentum."""
    m1, m2 = r1 ** 3, r2 ** 3
    v1, v2 = v_rel * m2 / (m1 + m2), -v_rel * m1 / (m1 + m2)
    return sim.add_particles([[0.0, 0.0, 0.0], [r1 + r2 + gap, 0.0, 0.0]], radius=[r1, r2],
                             density=RHO, v=[[v1, 0, 0], [v2, 0, 0]])


def set_gap(sim, r1: float, r2: float, gap: float) -> None:
    rows = sim.state.index_of([1, 2])
    sim.state.x[rows[0]] = (0.0, 0.0, 0.0)
    sim.state.x[rows[1]] = (r1 + r2 + gap, 0.0, 0.0)


def normal_force_on_1(sim) -> float:
    """The pair's normal force, positive = repulsive (pushes sphere 1 towards −x)."""
    return -float(sim.extract("f")[0, 0])


def contact_active(sim) -> bool:
    from jkrdem.contact.history import ACTIVE
    nl = sim.neighbor
    return bool(nl.n_pairs > 0 and nl.hist[: nl.n_pairs, ACTIVE].any())


def impact(model: str, v: float, dt: float, *, e: float = 1.0, max_steps: int = 400_000,
           chunk: int = 1000, l: float = 1.0) -> tuple[float, bool]:
    """Head-on impact of two equal spheres (radius ℓ·R: with ``coarsegraining ℓ``, which
    scales w by ℓ) at relative speed v, started half a step's travel apart; runs until the
    contact has formed and ended. Returns (restitution, ended)."""
    sim = make_sim(model, e=e)
    if l != 1.0:
        sim.set_coarse_graining(l)
    place_pair(sim, l * R, l * R, gap=0.5 * v * dt, v_rel=v)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = dt
    sim.run(0)
    steps = 0
    while steps < max_steps:
        sim.run(chunk)
        steps += chunk
        vx = sim.extract("v")[:, 0]
        if vx[1] - vx[0] > 0 and not contact_active(sim):
            return (vx[1] - vx[0]) / v, True
    vx = sim.extract("v")[:, 0]
    return (vx[1] - vx[0]) / v, False


class Recorder(Fix):
    """Records, at every real step, the force on the particle of row 0 (the set-up evaluation
    of ``run`` is skipped, as the integrator does not use it)."""

    def __init__(self):
        super().__init__("validate_recorder")
        self.f: list[np.ndarray] = []

    def post_force(self, sim, update):
        if update:
            self.f.append(sim.state.f[0].copy())


def fit_slope(t, y) -> float:
    return float(np.polyfit(np.asarray(t), np.asarray(y), 1)[0])


def rel(a: float, b: float) -> float:
    return abs(a - b) / abs(b) if b != 0 else math.inf
