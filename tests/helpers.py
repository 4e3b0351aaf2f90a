"""Shared set-up for the physics tests. The closed forms (JKR theory of docs/spec.md §3, §4, E*)
live in jkrdem.tools.validate.theory, written out independently of the engine's kernels, so the
tests and ``jkrdem validate`` compare the code with one set of formulas."""
from __future__ import annotations

from jkrdem.tools.validate import theory as _theory
from jkrdem.tools.validate.theory import JKRTheory  # noqa: F401  (the tests import it from here)
# the set-up of a pair and its force, shared with jkrdem validate's cases (one source of truth)
from jkrdem.tools.validate.cases._setup import (  # noqa: F401
    impact, make_sim, normal_force_on_1, place_pair, set_gap)

E, NU, RHO = 1e7, 0.25, 2500.0
GAMMA = 0.05            # cohesionEnergyDensity (surface energy of one surface)
W = 2 * GAMMA           # work of adhesion


def e_star(E1=E, nu1=NU, E2=E, nu2=NU) -> float:
    """E* of docs/spec.md §0, by default for two spheres of the test material."""
    return _theory.e_star(E1, nu1, E2, nu2)


def hertz_lines(E: float = 1e7, nu: float = 0.25, e: float = 0.5, mu: float = 0.5) -> str:
    """The material and pair-style lines of a one-type Hertz script with tangential history,
    for the script tests whose subject is something else."""
    return (f"fix m1 all property/global youngsModulus peratomtype {E:g}\n"
            f"fix m2 all property/global poissonsRatio peratomtype {nu:g}\n"
            f"fix m3 all property/global coefficientRestitution peratomtypepair 1 {e:g}\n"
            f"fix m4 all property/global coefficientFriction peratomtypepair 1 {mu:g}\n"
            "pair_style gran model hertz tangential history\npair_coeff * *\n")
