"""Liquid-bridge case (docs/spec.md §7, ``cohesion easo/capillary/viscous``): the capillary
force of a pair against the Soulié et al. (2006) closed form, as the surfaces are drawn apart
from contact to beyond the rupture distance (displacement-controlled, no integrator, at rest, so
the viscous part is zero)."""
from __future__ import annotations

import math

import numpy as np

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import HERTZ, make_sim, normal_force_on_1, place_pair, set_gap

MODEL = f"{HERTZ} cohesion easo/capillary/viscous"
R1, R2 = 1.0e-3, 1.5e-3
SIGMA, PHI, THETA_DEG = 0.072, 0.01, 30.0


def capillary(quick: bool) -> CaseResult:
    props = {"surfaceLiquidContentInitial": ("scalar", PHI), "surfaceTension": ("scalar", SIGMA),
             "fluidViscosity": ("scalar", 1e-3), "contactAngle": ("peratomtype", [THETA_DEG]),
             "minSeparationDistanceRatio": ("scalar", 0.01),
             "maxSeparationDistanceRatio": ("scalar", 1.1)}
    sim = make_sim(MODEL, e=0.9, gamma=None, props=props)
    place_pair(sim, R1, R2, gap=-1e-6)
    sim.run(1)                                 # touching: the bridge forms
    theta = math.radians(THETA_DEG)
    s_rupt = theory.rupture_distance(theory.bridge_volume(R1, R2, PHI), theta)
    # offset by a quarter step so that no point falls on s_rupt itself
    n = 24 if quick else 120
    fracs = (np.arange(n) + 0.25) * 1.25 / n
    forces = []
    for f in fracs:
        set_gap(sim, R1, R2, f * s_rupt)
        sim.run(1)
        forces.append(normal_force_on_1(sim))
    forces = np.array(forces)
    expected = np.array([theory.capillary_force(f * s_rupt, R1, R2, PHI, theta, SIGMA)
                         if f < 1.0 else 0.0 for f in fracs])
    f0 = abs(theory.capillary_force(0.0, R1, R2, PHI, theta, SIGMA))
    err = float(np.max(np.abs(forces[fracs < 1] / expected[fracs < 1] - 1)))
    after = float(np.max(np.abs(forces[fracs >= 1]))) / f0
    grid = np.linspace(0.0, 1.0, 200)
    th = [theory.capillary_force(g * s_rupt, R1, R2, PHI, theta, SIGMA) for g in grid]
    return CaseResult(
        "capillary_bridge", "Capillary force vs separation (liquid bridge)",
        "F = −πσ sqrt(r_i r_j)(exp(A s/R₂ + B) + C), R₂ = max(r_i, r_j), V* = V/R₂³, "
        "A = −1.1 V*^(−0.53), B = (−0.148 ln V* − 0.96)θ² − 0.0082 ln V* + 0.48, "
        "C = 0.0018 ln V* + 0.078 (Soulié et al. 2006); bridge volume V = Σ ½V_i(1 − sqrt(1 − "
        "r_j²/(r_i + r_j)²)); rupture at s_rupt = (1 + θ/2)V^(1/3) (Lian et al. 1993).",
        "docs/spec.md §7",
        [Check("force while the bridge holds", err, 1e-10, "max |F/F_theory − 1|",
               "one evaluation of the same closed form in another order of operations: "
               "rounding (~1e-15) with a margin of 10⁴"),
         Check("no force beyond s_rupt", after, 0.0, "max |F|/|F(0)| for s > s_rupt",
               "exact: the bridge has ruptured")],
        [Panel("surface gap s/s_rupt (–)", "capillary force F (N, negative = attractive)", [
            Series("theory: Soulié et al.", as_list(grid), as_list(th), "theory", "k-"),
            Series("theory: ruptured", [1.0, 1.25], [0.0, 0.0], "theory", "k--"),
            Series("measured", as_list(fracs), as_list(forces), style="o")],
            "capillary bridge between two spheres")],
        notes=f"r = 1 mm and 1.5 mm, liquid content {PHI:g}, σ = {SIGMA:g} N/m, θ = "
              f"{THETA_DEG:g}°: s_rupt = {s_rupt:.3e} m.")
