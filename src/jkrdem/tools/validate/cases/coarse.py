"""Coarse-graining equivalence (docs/spec.md §8): ``coarsegraining ℓ`` scales the radii by ℓ and
the JKR work of adhesion w by ℓ.

Pair (both modes): with R* → ℓR*, w → ℓw, m* → ℓ³m*, the pull-off force F_c = 1.5πwR* grows as
ℓ², δ_c = (3/4)(π²w²R*/E*²)^(1/3) as ℓ, the loss per impact W = 0.93550 F_c δ_c as ℓ³, like the
mass: the sticking velocity sqrt(2W/m*) and the whole restitution curve e(v) are unchanged. The
coarse pair must reproduce the original pair's e(v) (and both the closed form).

Bed (full report only, about a minute): examples/coarse_graining/in.pack, the poured JKR bed of
tests/test_coarse_graining_study.py: ℓ = 2 (four seeds) reproduces the ℓ = 1 bed's bulk packing
fraction within 2 %."""
from __future__ import annotations

import numpy as np

import jkrdem

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import ES, MASS, R, W
from .jkr import restitution_points

L_CG = 2.0
SEEDS = [(32452843, 15485863), (32452867, 15485917), (32452883, 15485927),
         (32452909, 15485933)]
SIDE, MARGIN = 0.024, 3.0
PACK = """
units si
atom_style granular
boundary p p f
coarsegraining ${l}
region box block 0 0.024 0 0.024 0 0.13 units box
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global cohesionEnergyDensity peratomtypepair 1 1.0
pair_style gran model jkr tangential history
pair_coeff * *
fix floor all wall/gran model jkr tangential history primitive type 1 zplane 0.0
fix pts all particletemplate/sphere ${tseed} atom_type 1 density constant 2500 radius uniform number 0.0009 0.0011
fix pdd all particledistribution/discrete 49979687 1 pts 1.0
region fill block 0 0.024 0 0.024 0.002 0.12 units box
fix ins all insert/pack seed ${seed} distributiontemplate pdd maxattempt 200 insert_every once overlapcheck yes all_in yes volumefraction_region 0.3 region fill
variable dt equal 2.0e-5*${l}
timestep ${dt}
fix integrate all nve/sphere
fix gravity all gravity 9.81 vector 0 0 -1
run $(round(0.3/v_dt))
"""


def _in_slab(z, r, a, b):
    """Volume of each sphere between the planes z = a and z = b (spherical segments)."""
    lo, hi = np.clip(a - z, -r, r), np.clip(b - z, -r, r)
    prim = lambda t: r * r * t - t ** 3 / 3.0  # noqa: E731
    return np.pi * np.maximum(prim(hi) - prim(lo), 0.0)


def bulk_packing(z, r, area) -> float:
    """Solid fraction from MARGIN diameters above the floor to MARGIN below the free surface
    (where the slab profile first exceeds half the bulk value, read from the top down), as
    examples/coarse_graining/analysis.py measures it."""
    d = 2.0 * float(np.mean(r))
    w = d / 4
    edges = np.arange(0.0, float(np.max(z + r)) + w, w)
    phi = np.array([_in_slab(z, r, a, a + w).sum() for a in edges[:-1]]) / (area * w)
    zc = 0.5 * (edges[1:] + edges[:-1])
    guess = float(np.median(phi[(zc > MARGIN * d) & (phi > 0.3)]))
    surface = float(zc[np.flatnonzero(phi > 0.5 * guess)[-1]])
    lo, hi = MARGIN * d, surface - MARGIN * d
    return float(_in_slab(z, r, lo, hi).sum() / (area * (hi - lo)))


def _bed(l: int, seed: tuple[int, int]) -> float:
    sim = jkrdem.Simulation(units="si", quiet=True)
    for name, value in (("l", l), ("seed", seed[0]), ("tseed", seed[1])):
        sim.command(f"variable {name} index {value}")
    sim.commands_string(PACK)
    return bulk_packing(sim.extract("x")[:, 2], sim.extract("radius"), SIDE ** 2)


def coarse_graining(quick: bool) -> CaseResult:
    fine_th = theory.JKRTheory(W, ES, R / 2)
    coarse_th = theory.JKRTheory(L_CG * W, ES, L_CG * R / 2)
    v_s = fine_th.sticking_velocity(MASS / 2)
    v_s_coarse = coarse_th.sticking_velocity(L_CG ** 3 * MASS / 2)
    _, fine = restitution_points(quick, 1.0)
    _, coarse = restitution_points(quick, L_CG)
    k = np.array([p[0] for p in fine])
    e1, e2 = np.array([p[1] for p in fine]), np.array([p[1] for p in coarse])
    checks = [
        Check("coarse pair e(v) = original pair e(v)", float(np.max(np.abs(e2 - e1))), 1e-9,
              "max |e_ℓ=2 − e_ℓ=1|",
              "with Δt ∝ ℓ the coarse run is the original run in rescaled units (lengths and "
              "times × ℓ, masses × ℓ³, forces × ℓ², velocities unchanged), so only round-off "
              "separates them (measured ~1e-15); any scaling other than w × ℓ breaks this"),
        Check("coarse pair against sqrt(1 − (v_s/v)²)",
              float(np.max(np.abs(e2 - theory.jkr_restitution(k, 1.0)))), 1e-3,
              "max |e_ℓ=2 − e_theory|", "as for the original pair (jkr_general_restitution)"),
        Check("v_s unchanged by the scaling (theory)", abs(v_s_coarse / v_s - 1), 1e-12,
              "|v_s,ℓ/v_s − 1|", "F_c δ_c/m* is invariant under R → ℓR, w → ℓw: round-off only")]
    grid = np.linspace(0.5, max(k) * 1.05, 300)
    panels = [Panel("impact velocity v/v_s (–)", "coefficient of restitution e (–)", [
        Series("theory: sqrt(1 − (v_s/v)²), both ℓ", as_list(grid),
               as_list(theory.jkr_restitution(grid, 1.0)), "theory", "k-"),
        Series("measured, ℓ = 1 (r = 1 mm)", as_list(k), as_list(e1), style="o"),
        Series(f"measured, ℓ = {L_CG:g} (r = {L_CG:g} mm, w × {L_CG:g})", as_list(k),
               as_list(e2), style="x")], "coarse-graining: pair restitution", xlog=True)]
    notes = "Pair: two spheres, jkr/general, e = 1, as jkr_general_restitution."
    if not quick:
        phi1 = _bed(1, SEEDS[0])
        phi2 = [_bed(2, s) for s in SEEDS]
        ratio = float(np.mean(phi2)) / phi1 - 1
        checks.append(Check("bed: bulk packing fraction, ℓ = 2 vs ℓ = 1", abs(ratio), 0.02,
                            "|φ_ℓ=2/φ_ℓ=1 − 1|",
                            "the acceptance bound; seed-to-seed spread of one bed ≈ 0.5 %, "
                            "so the 4-seed mean is good to ~0.3 %"))
        checks.append(Check("bed: adhesion matters (φ_ℓ=1 below 0.575)", max(phi1 - 0.575, 0.0),
                            0.0, "max(φ_ℓ=1 − 0.575, 0)",
                            "without adhesion the pour packs to 0.599: the 2 % bound is a "
                            "quarter of the effect being scaled"))
        mean2 = float(np.mean(phi2))
        panels.append(Panel("seed of the ℓ = 2 bed (–)", "bulk packing fraction φ (–)", [
            Series("reference: ℓ = 1 bed (seed 1)", [0.5, 4.5], [phi1, phi1], "theory", "k-"),
            Series("reference ± 2 % (the bound)", [0.5, 4.5, None, 0.5, 4.5],
                   [phi1 * 1.02, phi1 * 1.02, None, phi1 * 0.98, phi1 * 0.98], "theory", "k:"),
            Series("measured, ℓ = 2, mean of 4 seeds", [0.5, 4.5], [mean2, mean2], "line",
                   "C0--"),
            Series("measured, ℓ = 2", [1.0, 2.0, 3.0, 4.0], as_list(phi2), style="C0o")],
            "coarse-graining: poured JKR bed"))
        notes += (f" Bed: φ(ℓ = 1) = {phi1:.4f}, φ(ℓ = 2) = "
                  + ", ".join(f"{p:.4f}" for p in phi2) + ".")
    return CaseResult(
        "coarse_graining", "Coarse-graining equivalence (ℓ = 2, w × ℓ)",
        "R → ℓR, w → ℓw: F_c ∝ ℓ², δ_c ∝ ℓ, W = 0.93550 F_c δ_c ∝ ℓ³ ∝ m*, so v_s = sqrt(2W/m*) "
        "and e(v) = sqrt(1 − (v_s/v)²) are the same for the coarse pair; the full report also "
        "pours the bed of examples/coarse_graining and compares bulk packing fractions.",
        "docs/spec.md §4, §8", checks, panels, notes=notes)
