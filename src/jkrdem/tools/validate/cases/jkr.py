"""JKR cases (docs/spec.md §3, §4): the force–overlap curve of ``jkr`` and ``jkr/general``
through loading, unloading and the neck, and the restitution curve of ``jkr/general``.

The force curves are displacement-controlled: no integrator, sphere 2 is placed at each overlap
and one step is run (a step, unlike ``run 0``, updates the contact flag), so the measured force
is the engine's contact law at exactly that overlap."""
from __future__ import annotations

import functools
import math

import numpy as np

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import ES, JKR, JKR_GENERAL, MASS, R, W, impact, make_sim, normal_force_on_1, \
    place_pair, set_gap

R_STAR = R / 2
TH = theory.JKRTheory(W, ES, R_STAR)
CURVE_TOL = 1e-7
CURVE_WHY = ("the engine solves the contact-radius quartic to ≤ 1e-10 relative and the overlap "
             "comes from positions (round-off ~1e-16 of a diameter); near δ = −δ_c the map δ → a "
             "has an infinite slope, so a is conditioned to sqrt(ε) ≈ 1e-8 for any method: "
             "1e-7·F_c leaves a margin of 10 over that")


def _sweep(model: str, deltas: np.ndarray) -> np.ndarray:
    sim = make_sim(model, e=1.0)
    place_pair(sim, R, R, gap=-deltas[0])
    forces = []
    for d in deltas:
        set_gap(sim, R, R, -float(d))
        sim.run(1)
        forces.append(normal_force_on_1(sim))
    return np.array(forces)


def _grid(h: float):
    """Loading from −0.5 δ_c to 3 δ_c, unloading to −1.2 δ_c, in steps h·δ_c, offset by 0.3 h
    so that no point falls on δ = 0, −0.48075 δ_c or −δ_c (where the law switches)."""
    dc = TH.delta_c
    load = np.arange(-0.5 + 0.3 * h, 3.0, h) * dc
    unload = np.arange(3.0 - 0.3 * h, -1.2, -h) * dc
    return load, unload


def _theory_branch(deltas, attached):
    f = np.zeros(len(deltas))
    f[attached] = TH.force_of_delta(deltas[attached])
    return f


def _curve_check(deltas, forces, attached, label):
    expected = _theory_branch(deltas, attached)
    err = float(np.max(np.abs(forces - expected)) / TH.Fc)
    return Check(f"{label}: force curve", err, CURVE_TOL, "max |F − F_JKR(δ)|/F_c", CURVE_WHY)


def force_curve_general(quick: bool) -> CaseResult:
    h = 0.01 if quick else 0.002
    dc = TH.delta_c
    load, unload = _grid(h)
    checks, measured = [], []
    f_load = _sweep(JKR_GENERAL, np.concatenate([load, unload]))[: len(load)]
    checks.append(_curve_check(load, f_load, load >= 0.0, "loading"))
    measured.append(Series("measured, loading", as_list(load / dc), as_list(f_load / TH.Fc),
                           style="^"))
    for mode, ratio, marker in (("critical", 1.0, "o"), ("pulloff", theory.PULLOFF_RATIO, "s")):
        model = f"{JKR_GENERAL} settings breakAt {mode}"
        both = _sweep(model, np.concatenate([load, unload]))
        f = both[len(load):]
        checks.append(_curve_check(unload, f, unload >= -ratio * dc, f"unloading, {mode}"))
        attached = f != 0.0
        last = unload[attached][-1]
        checks.append(Check(f"breakAt {mode}: last attached δ/δ_c", abs(last / dc + ratio), h,
                            f"|δ_last/δ_c + {ratio:g}|",
                            "the sweep steps by h·δ_c, so the last attached point lies within "
                            "one step above the break point"))
        # the grid point nearest the maximum tension is within h of it: theory's own drop there
        near = -TH.force_of_delta(np.array([-theory.PULLOFF_RATIO + s * h for s in (-1, 1)
                                            if mode == "critical" or s > 0]) * dc) / TH.Fc
        tol = max(float(np.max(1.0 - near)), 1e-12)
        checks.append(Check(f"breakAt {mode}: largest tension", abs(-f.min() / TH.Fc - 1.0), tol,
                            "|max(−F)/F_c − 1|",
                            f"F_c is the flat maximum at −0.48075 δ_c: a grid point lies within "
                            f"one step h = {h:g} δ_c of it, where the theory itself is {tol:.1e} "
                            f"below F_c"))
        measured.append(Series(f"measured, unloading (breakAt {mode})", as_list(unload / dc),
                               as_list(f / TH.Fc), style=marker))
    branch = np.linspace(-1.0, 3.0, 400) * dc
    th_series = [Series("theory: F_JKR on the stable branch", as_list(branch / dc),
                        as_list(TH.force_of_delta(branch) / TH.Fc), "theory", "k-"),
                 Series("theory: approach (no force before touch)", [-0.5, 0.0], [0.0, 0.0],
                        "theory", "k--")]
    return CaseResult(
        "jkr_general_force_curve", "JKR force–overlap curve, jkr/general (with the neck)",
        "δ = a²/R* − sqrt(2πwa/E*), F = 4E*a³/(3R*) − sqrt(8πwE*a³), w = 2γ, "
        "F_c = 1.5πwR*, δ_c = (3/4)(π²w²R*/E*²)^(1/3). Approach: no force until δ = 0, then "
        "the jump to −(8/9)F_c; unloading follows the stable branch through the neck (δ < 0) "
        "and breaks at −δ_c (breakAt critical, F = −(5/9)F_c) or at −0.48075 δ_c "
        "(breakAt pulloff, the maximum tension F = −F_c).", "docs/spec.md §3, §4", checks,
        [Panel("overlap δ/δ_c (–)", "normal force F/F_c (–, positive = repulsive)",
               th_series + measured, "jkr/general: loading and unloading")],
        notes=f"Pair of r = {R * 1e3:g} mm spheres, E = 10 MPa, ν = 0.25, γ = 0.05 J/m²: "
              f"F_c = {TH.Fc:.3e} N, δ_c = {dc:.3e} m; step {h:g} δ_c.")


def force_curve_simplified(quick: bool) -> CaseResult:
    h = 0.01 if quick else 0.002
    dc = TH.delta_c
    load, unload = _grid(h)
    both = _sweep(JKR, np.concatenate([load, unload]))
    deltas = np.concatenate([load, unload])
    checks = [_curve_check(deltas, both, deltas > 0.0, "loading and unloading")]
    apart = deltas <= 0.0
    checks.append(Check("no force for δ ≤ 0", float(np.max(np.abs(both[apart]))) / TH.Fc, 0.0,
                        "max |F|/F_c where δ ≤ 0",
                        "exact: the model adds nothing once the spheres are apart (no neck)"))
    grid = np.linspace(0.0, 3.0, 300) * dc
    return CaseResult(
        "jkr_force_curve", "JKR force–overlap curve, jkr (simplified: no neck)",
        "F = F_JKR(a(δ)) for δ > 0 (same curve as jkr/general), no force for δ ≤ 0 on "
        "approach and on unloading alike: the force jumps between 0 and −(8/9)F_c = "
        "−(4/3)πwR* at δ = 0.", "docs/spec.md §3", checks,
        [Panel("overlap δ/δ_c (–)", "normal force F/F_c (–, positive = repulsive)", [
            Series("theory: F_JKR for δ > 0", as_list(grid / dc),
                   as_list(TH.force_of_delta(grid) / TH.Fc), "theory", "k-"),
            Series("theory: no force for δ ≤ 0", [-1.2, 0.0], [0.0, 0.0], "theory", "k--"),
            Series("measured, loading", as_list(load / dc), as_list(both[: len(load)] / TH.Fc),
                   style="^"),
            Series("measured, unloading", as_list(unload / dc),
                   as_list(both[len(load):] / TH.Fc), style="o")], "jkr: loading and unloading")],
        notes=f"Same pair and material as jkr/general; step {h:g} δ_c.")


@functools.lru_cache(maxsize=None)
def restitution_points(quick: bool, l: float = 1.0):
    """(v/v_s, measured e, ended) of head-on impacts of two spheres (e = 1: no dashpot, the
    neck's hysteresis is the only loss); radius ℓ·1 mm with ``coarsegraining ℓ``. Lengths
    (δ_c, δ_max) and so contact times grow as ℓ at the same speed: Δt ∝ ℓ keeps the steps per
    contact. Cached: the coarse-graining case reuses the ℓ = 1 impacts (deterministic)."""
    factors = [0.8, 1.2, 2.0, 5.0] if quick else [0.6, 0.8, 0.95, 1.05, 1.2, 1.5, 2.0, 3.0,
                                                  5.0, 10.0]
    v_s = TH.sticking_velocity(MASS / 2)
    out = []
    for k in factors:
        stick = k < 1.0
        e, ended = impact(JKR_GENERAL, k * v_s, l * (2e-8 if not stick else 5e-8), l=l,
                          max_steps=60_000 if stick else 400_000, chunk=2000)
        out.append((k, e if ended else 0.0, ended))
    return v_s, tuple(out)


def restitution_general(quick: bool) -> CaseResult:
    v_s, pts = restitution_points(quick)
    k = np.array([p[0] for p in pts])
    e = np.array([p[1] for p in pts])
    ended = np.array([p[2] for p in pts])
    err = float(np.max(np.abs(e - theory.jkr_restitution(k, 1.0))))
    wrong_stick = int(np.sum(ended != (k > 1.0)))
    grid = np.linspace(0.5, max(k) * 1.05, 400)
    return CaseResult(
        "jkr_general_restitution", "Restitution vs impact velocity, jkr/general",
        "Without a dashpot the neck's hysteresis loses W = 0.93550 F_c δ_c per impact, so "
        "the sticking velocity is v_s = sqrt(2W/m*) and e(v) = sqrt(1 − (v_s/v)²) above it, "
        "0 below (the pair stays stuck).", "docs/spec.md §4",
        [Check("e(v) against sqrt(1 − (v_s/v)²)", err, 1e-3, "max |e − e_theory|",
               "Δt = 2e-8 s resolves δ_c (9e-7 m) in > 500 steps at 10 v_s, so the touch and "
               "break jumps cost < 1e-3 in e (velocity Verlet applies each jump up to half a step early or late)"),
         Check("stuck below v_s, rebound above", float(wrong_stick), 0.0,
               "impacts on the wrong side of v_s",
               "below v_s the rebound energy cannot pay for the neck: the pair is still in "
               "contact after several contact times (60 000 steps of 5e-8 s)")],
        [Panel("impact velocity v/v_s (–)", "coefficient of restitution e (–)", [
            Series("theory: sqrt(1 − (v_s/v)²)", as_list(grid),
                   as_list(theory.jkr_restitution(grid, 1.0)), "theory", "k-"),
            Series("measured", as_list(k), as_list(e), style="o")],
            "jkr/general: restitution and sticking", xlog=True)],
        notes=f"Two r = 1 mm spheres, e = 1 (no dashpot): v_s = {v_s:.4e} m/s.")
