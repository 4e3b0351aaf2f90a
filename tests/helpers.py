"""Shared set-up for the physics tests. The closed forms (JKR theory of docs/spec.md §3, §4, E*)
live in jkrdem.tools.validate.theory, written out independently of the engine's kernels, so the
tests and ``jkrdem validate`` compare the code with one set of formulas."""
from __future__ import annotations

import math

import numpy as np

import jkrdem
from jkrdem.tools.validate import theory as _theory
from jkrdem.tools.validate.theory import JKRTheory  # noqa: F401  (the tests import it from here)

E, NU, RHO = 1e7, 0.25, 2500.0
GAMMA = 0.05            # cohesionEnergyDensity (surface energy of one surface)
W = 2 * GAMMA           # work of adhesion


def e_star(E1=E, nu1=NU, E2=E, nu2=NU) -> float:
    """E* of docs/spec.md §0, by default for two spheres of the test material."""
    return _theory.e_star(E1, nu1, E2, nu2)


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
