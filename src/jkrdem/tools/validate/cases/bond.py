"""Parallel-bond cases (docs/spec.md §7): the four beam laws of one bond under prescribed
motion, and a bonded chain as a cantilever against Euler–Bernoulli.

    F_n = k_n A ΔL,  F_t = k_t A s,  T_n = k_t J Δθ_n,  T_t = k_n I Δθ_t,
    r_b = λ min(r_i, r_j), A = π r_b², I = π r_b⁴/4, J = π r_b⁴/2.
One model string serves both cases (one kernel to compile): the contact is off while bonded,
which the two-sphere cases do not need (the spheres sit 10 µm apart) and the cantilever does."""
from __future__ import annotations

import math

import numpy as np

import jkrdem
from jkrdem.contact.history import BOND
from jkrdem.integrate.fixes import MoveLinear

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import R, make_sim, place_pair

MODEL = ("model hertz tangential history cohesion bond settings disableNormalWhenBonded on "
         "disableTangentialWhenBonded on dampingBond off")
GAP, LAMBDA, KN, KT, DT = 1e-5, 0.8, 1e10, 4e9, 1e-7
L0 = 2 * R + GAP
AREA, INERTIA, POLAR = theory.bond_section(LAMBDA * R)


def _bond_sim(props: dict, *, lo=(-0.05,) * 3, hi=(0.05,) * 3):
    sim = make_sim(MODEL, e=1.0, gamma=None, lo=lo, hi=hi,
                   props={"tsCreateBond": ("scalar", [1]),
                          **{k: ("peratomtypepair", [[v]]) for k, v in props.items()}})
    return sim


def _pair():
    sim = _bond_sim({"radiusMultiplierBond": LAMBDA, "normalBondStiffnessPerUnitArea": KN,
                     "tangentialBondStiffnessPerUnitArea": KT, "createDistanceBond": 2.5e-3,
                     "maxDistanceBond": 3e-3, "maxSigmaBond": 1e30, "maxTauBond": 1e30})
    place_pair(sim, R, R, GAP)
    sim.dt = DT
    sim.run(1)                                # the bond forms, unloaded
    return sim


def _move(sim, velocity):
    sim.define_group("moved", sim.state.index_of([2]))
    sim.add_fix(MoveLinear("move", velocity, "moved"))


def _law(kind: str, n: int):
    """(displacement, load) pairs of one law, measured every 100 steps, and the stiffness."""
    sim = _pair()
    rows = sim.state.index_of([1, 2])
    if kind == "tension":
        _move(sim, (2e-2, 0.0, 0.0))
    elif kind == "compression":
        _move(sim, (-2e-2, 0.0, 0.0))
    elif kind == "shear":
        _move(sim, (0.0, 1e-2, 0.0))
    elif kind == "torsion":
        sim.state.omega[rows[0]] = (3.0, 0.0, 0.0)
    else:                                     # bending: ω_1 = −ω_2, the bond centre stays put
        sim.state.omega[rows[0]] = (0.0, 0.0, 2.0)
        sim.state.omega[rows[1]] = (0.0, 0.0, -2.0)
    disp, load = [], []
    for k in range(1, n + 1):
        sim.run(100)
        t = 100 * k * DT
        x, f, tq = sim.extract("x"), sim.extract("f")[0], sim.extract("torque")[0]
        d = x[0] - x[1]
        nrm = d / np.linalg.norm(d)
        if kind in ("tension", "compression"):
            disp.append(np.linalg.norm(d) - L0)
            load.append(f[0])                         # + pulls sphere 1 towards sphere 2
        elif kind == "shear":
            disp.append(1e-2 * t)
            load.append(np.linalg.norm(f - np.dot(f, nrm) * nrm))
        elif kind == "torsion":
            disp.append(3.0 * t)
            load.append(-tq[0])
        else:
            disp.append(4.0 * t)
            load.append(-tq[2])
    stiff = {"tension": KN * AREA, "compression": KN * AREA, "shear": KT * AREA,
             "torsion": KT * POLAR, "bending": KN * INERTIA}[kind]
    return np.array(disp), np.array(load), stiff


def beam_laws(quick: bool) -> CaseResult:
    n = 4 if quick else 10
    panels, errs = [], {}
    units = {"tension": ("stretch L − L_0 (m)", "normal force (N)"),
             "compression": ("stretch L − L_0 (m)", "normal force (N)"),
             "shear": ("shear displacement s (m)", "shear force |F_t| (N)"),
             "torsion": ("twist Δθ_n (rad)", "twisting moment T_n (N·m)"),
             "bending": ("relative bending angle Δθ_t (rad)", "bending moment T_t (N·m)")}
    label = {"tension": "k_n A ΔL", "compression": "k_n A ΔL", "shear": "k_t A s",
             "torsion": "k_t J Δθ_n", "bending": "k_n I Δθ_t"}
    for kind in units:
        d, f, k = _law(kind, n)
        errs[kind] = float(np.max(np.abs(f - k * d)) / np.max(np.abs(k * d)))
        grid = np.linspace(0.0, d[-1], 20)
        panels.append(Panel(*units[kind], [
            Series(f"theory: {label[kind]}", as_list(grid), as_list(k * grid), "theory", "k-"),
            Series("measured", as_list(d), as_list(f), style="o")], f"bond: {kind}"))
    why = ("the normal law is explicit in the positions and the others are sums of exact "
           "increments, so only round-off remains (~1e-13), except shear: the stored force is "
           "rotated with the pair by projection, which differs from a rigid rotation by "
           "~(s/L)²/6 ≈ 4e-8; 1e-6 allows that")
    checks = [Check(f"{kind} law", e, 1e-6, "max |load − theory|/max |theory|", why)
              for kind, e in errs.items()]
    return CaseResult(
        "bond_beam_laws", "Parallel bond: normal, shear, torsion and bending laws",
        "F_n = k_n A ΔL, F_t = k_t A s, T_n = k_t J Δθ_n, T_t = k_n I Δθ_t with r_b = λ min(r_i, "
        "r_j), A = πr_b², I = πr_b⁴/4, J = πr_b⁴/2 (Potyondy & Cundall 2004).",
        "docs/spec.md §7", checks, panels,
        notes=f"Two r = 1 mm spheres 10 µm apart, λ = {LAMBDA:g}, k_n = {KN:g} Pa/m, "
              f"k_t = {KT:g} Pa/m, motion prescribed (no integrator), Δt = {DT:g} s.")


def cantilever(quick: bool) -> CaseResult:
    """A chain of n touching spheres bonded to its neighbours, sphere 1 clamped, under its own
    weight; the tip sphere has half the density (trapezoidal lumping), which makes the discrete
    chain's tip deflection exactly w L⁴/(8EI) with EI = k_n I ℓ (ℓ = 2r), plus the bonds'
    shear compliance Σ V_k/(k_t A) (tests/contact/test_bond.py explains the sums)."""
    n, rho, g, kn = 11, 2500.0, 9.81, 3e10
    sim = _bond_sim({"radiusMultiplierBond": 1.0, "normalBondStiffnessPerUnitArea": kn,
                     "tangentialBondStiffnessPerUnitArea": kn, "createDistanceBond": 2.2 * R,
                     "maxDistanceBond": 3 * R}, lo=(-0.01, -0.01, -0.03), hi=(0.03, 0.01, 0.01))
    x = np.zeros((n, 3))
    x[:, 0] = 2 * R * np.arange(n)
    sim.add_particles(x, radius=R, density=rho)
    tip = sim.state.index_of([n])
    sim.state.density[tip] = 0.5 * rho
    sim.state.update_mass(tip)
    sim.define_group("clamp", sim.state.index_of([1]))
    sim.define_group("free", sim.state.index_of(list(range(2, n + 1))))
    sim.add_fix(MoveLinear("clamp", (0.0, 0.0, 0.0), "clamp"))
    sim.add_fix(jkrdem.NVESphere("nve", "free"))
    sim.dt = 2e-6
    sim.run(1)
    bonds = int((sim.neighbor.hist[: sim.neighbor.n_pairs, BOND] != 0).sum())
    sim.add_fix(jkrdem.Gravity("g", g, (0, 0, -1), "free"))
    s = sim.state
    last, tips = 0.0, []
    for _ in range(800):       # kinetic damping: zero all velocities after each energy peak
        sim.run(50)
        ke = float(np.sum(s.mass * (0.5 * np.sum(s.v ** 2, 1)
                                    + 0.2 * s.radius ** 2 * np.sum(s.omega ** 2, 1))))
        if ke < last:
            s.v[:] = 0.0
            s.omega[:] = 0.0
            ke = 0.0
        last = ke
        tips.append(-float(sim.extract("x")[n - 1, 2]))
        if len(tips) > 40 and abs(tips[-1] - tips[-40]) < 1e-5 * tips[-1]:
            break
    ell, m = 2 * R, theory.sphere_mass(R, rho)
    EI = kn * (math.pi * R ** 4 / 4) * ell
    L = (n - 1) * ell
    w = m * g / ell
    eb = float(theory.cantilever_deflection(L, w, L, EI))
    shear = 50 * m * g / (kn * math.pi * R ** 2)     # Σ_k V_k/(k_t A), V_k = (n − k − ½) m g
    pos = sim.extract("x")
    xs = np.linspace(0.0, L, 100)
    return CaseResult(
        "bond_cantilever", "Bonded chain as a cantilever (Euler–Bernoulli)",
        "Cantilever under its own weight w = mg/ℓ, EI = k_n I ℓ: y(x) = w x²(6L² − 4Lx + x²)/(24EI), "
        "tip w L⁴/(8EI); the bonds' shear compliance adds Σ V_k/(k_t A) = 50 mg/(k_t A).",
        "docs/spec.md §7",
        [Check("tip vs Euler–Bernoulli", abs(tips[-1] / eb - 1), 0.05, "|y_tip/y_EB − 1|",
               "the acceptance criterion; the shear compliance alone is 0.25 %"),
         Check("tip vs Euler–Bernoulli + shear", abs(tips[-1] / (eb + shear) - 1), 1e-3,
               "|y_tip/(y_EB + y_shear) − 1|",
               "what is left is the dynamic relaxation's convergence (stopped at 1e-5 relative "
               "change over 2000 steps)"),
         Check("all bonds formed and intact", float(abs(bonds - (n - 1))), 0.0,
               "|bonds − (n − 1)|", "exact: every neighbour pair is within createDistanceBond")],
        [Panel("position along the beam x (m)", "deflection y (m)", [
            Series("theory: Euler–Bernoulli", as_list(xs),
                   as_list(theory.cantilever_deflection(xs, w, L, EI)), "theory", "k-"),
            Series("theory: tip with shear compliance", [L], [eb + shear], "theory", "kx"),
            Series("measured (sphere centres)", as_list(pos[:, 0]), as_list(-pos[:, 2]),
                   style="o")], "bond: cantilever under its own weight")],
        notes=f"{n} spheres of r = 1 mm, k_n = k_t = {kn:g} Pa/m, λ = 1, Δt = 2e-6 s.")
