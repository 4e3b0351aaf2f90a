"""Shared set-up for the physics tests, and the closed-form JKR theory (spec §3, §4) written
out independently of the engine, so the tests compare the code with the formulas."""
from __future__ import annotations

import math

import numpy as np

import jkrdem

E, NU, RHO = 1e7, 0.25, 2500.0
GAMMA = 0.05            # cohesionEnergyDensity (surface energy of one surface)
W = 2 * GAMMA           # work of adhesion


def e_star(E1=E, nu1=NU, E2=E, nu2=NU) -> float:
    return 1.0 / ((1 - nu1 ** 2) / E1 + (1 - nu2 ** 2) / E2)


def make_sim(model: str, *, e: float = 0.5, mu: float = 0.5, gamma: float | None = GAMMA,
             boundary=("f", "f", "f"), lo=(-0.05, -0.05, -0.05), hi=(0.05, 0.05, 0.05),
             skin: float = 2e-4) -> jkrdem.Simulation:
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box(lo, hi, ntypes=1, boundary=boundary)
    sim.set_property("youngsModulus", "peratomtype", [E])
    sim.set_property("poissonsRatio", "peratomtype", [NU])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[e]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[mu]])
    if gamma is not None:
        sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[gamma]])
    sim.set_pair_model(model)
    sim.set_neighbor(skin)
    return sim


class JKRTheory:
    """Universal JKR curve for work of adhesion w, E* and R*: parametrised by â = a/a_0."""

    def __init__(self, w: float, Es: float, R: float):
        self.w, self.Es, self.R = w, Es, R
        self.a0 = (9 * math.pi * w * R ** 2 / (2 * Es)) ** (1 / 3)
        self.Fc = 1.5 * math.pi * w * R
        self.delta_c = 0.75 * (math.pi ** 2 * w ** 2 * R / Es ** 2) ** (1 / 3)

    def delta(self, a_hat):
        a = np.asarray(a_hat) * self.a0
        return a ** 2 / self.R - np.sqrt(2 * math.pi * self.w * a / self.Es)

    def force(self, a_hat):
        a = np.asarray(a_hat) * self.a0
        return 4 * self.Es * a ** 3 / (3 * self.R) - np.sqrt(8 * math.pi * self.w * self.Es * a ** 3)

    def a_hat_of_delta(self, delta):
        """Invert δ(â) on the stable branch by bisection (independent of the engine's Newton)."""
        lo, hi = 6 ** (-2 / 3), 1.0
        while self.delta(hi) < delta:
            hi *= 2
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self.delta(mid) < delta else (lo, mid)
        return 0.5 * (lo + hi)


def place_pair(sim, r1: float, r2: float, gap: float, v_rel: float = 0.0):
    """Particle 1 at the origin, particle 2 on +x with surface gap ``gap`` (negative = overlap);
    particle 2 approaches with speed v_rel split so that the total momentum is zero."""
    m1, m2 = r1 ** 3, r2 ** 3
    v1 = v_rel * m2 / (m1 + m2)
    v2 = -v_rel * m1 / (m1 + m2)
    return sim.add_particles([[0.0, 0.0, 0.0], [r1 + r2 + gap, 0.0, 0.0]], radius=[r1, r2],
                             density=RHO, v=[[v1, 0, 0], [v2, 0, 0]])


def set_gap(sim, r1: float, r2: float, gap: float) -> None:
    """Move particle 2 (id 2) so the surface gap is ``gap``; particle 1 stays at the origin."""
    rows = sim.state.index_of([1, 2])
    sim.state.x[rows[0]] = (0.0, 0.0, 0.0)
    sim.state.x[rows[1]] = (r1 + r2 + gap, 0.0, 0.0)


def normal_force_on_1(sim) -> float:
    """Normal force of the pair, positive = repulsive (pushes particle 1 towards −x)."""
    return -float(sim.extract("f")[0, 0])


def impact(model: str, v: float, dt: float, *, r: float = 1e-3, e: float = 1.0,
           max_steps: int = 400_000, chunk: int = 1000):
    """Head-on impact of two equal spheres at relative speed v, started just apart. Runs until
    the contact has formed and ended (or max_steps). Returns (restitution, steps, contact_ever_ended)."""
    sim = make_sim(model, e=e)
    place_pair(sim, r, r, gap=0.5 * v * dt, v_rel=v)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = dt
    sim.run(0)
    steps = 0
    from jkrdem.contact.history import ACTIVE
    while steps < max_steps:
        sim.run(chunk)
        steps += chunk
        active = sim.neighbor.n_pairs > 0 and sim.neighbor.hist[:, ACTIVE].any()
        vx = sim.extract("v")[:, 0]
        if vx[1] - vx[0] > 0 and not active:      # moving apart, contact over
            return (vx[1] - vx[0]) / v, steps, True
    vx = sim.extract("v")[:, 0]
    return (vx[1] - vx[0]) / v, steps, False


def hertz_lines(E: float = 1e7, nu: float = 0.25, e: float = 0.5, mu: float = 0.5) -> str:
    """The material and pair-style lines of a one-type Hertz script with tangential history,
    for the script tests whose subject is something else."""
    return (f"fix m1 all property/global youngsModulus peratomtype {E:g}\n"
            f"fix m2 all property/global poissonsRatio peratomtype {nu:g}\n"
            f"fix m3 all property/global coefficientRestitution peratomtypepair 1 {e:g}\n"
            f"fix m4 all property/global coefficientFriction peratomtypepair 1 {mu:g}\n"
            "pair_style gran model hertz tangential history\npair_coeff * *\n")
