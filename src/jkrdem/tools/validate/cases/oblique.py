"""Oblique impact of a sphere on a flat wall (Thornton, Cummins & Cleary 2013; Chung & Ooi 2011
test 6): the normalised tangential rebound velocity of the contact point and the normalised
rebound spin against the normalised incident angle, docs/spec.md §1, §5.

Normalisation (Maw, Barber & Fawcett 1976): with the incident normal speed v_n, the incident
tangential speed v_t (no initial spin) and the rebound velocity v_x, spin ω_y,
    Ψ1 = 2 v_t/(μ(1+e) v_n),  Ψ2 = 2 (v_x − r ω_y)/(μ(1+e) v_n),  Ω = 2 r ω_y/(μ(1+e) v_n).
Rigid-body gross sliding gives Ψ2 = Ψ1 − 7, Ω = 5 exactly whenever the contact slides all
through the impact. For smaller angles the contact sticks for part of the impact and the answer
depends on the tangential compliance (no closed form): the figure draws the sliding line over
the whole range, and only points with Ψ1 ≥ PSI_MIN are compared."""
from __future__ import annotations

import math

import numpy as np

import jkrdem

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import ES, HERTZ, MASS, R, make_sim

MU, VN = 0.3, 0.05
PSI_MIN = 8.0        # rigid-body sliding throughout needs Ψ1 ≥ 7; one unit of margin


def _impact(psi1: float) -> tuple[float, float]:
    """(Ψ2, Ω) of one elastic (e = 1) impact at normalised angle Ψ1."""
    e = 1.0
    vt = psi1 * MU * (1 + e) * VN / 2
    t_c = theory.hertz_contact_time(VN, ES, R, MASS)
    sim = make_sim(HERTZ, e=e, mu=MU, gamma=None)
    sim.add_particles([[0.0, 0.0, R + 1e-9]], radius=R, density=2500.0, v=[[vt, 0.0, -VN]])
    sim.add_fix(jkrdem.PlaneWall("floor", HERTZ, "zplane", 0.0, material_type=1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = t_c / 1000
    sim.run(int(1.25 * t_c / sim.dt) + 10)
    if sim.extract("x")[0, 2] <= R:
        return math.nan, math.nan
    v, w = sim.extract("v")[0], sim.extract("omega")[0]
    scale = MU * (1 + e) * VN / 2
    return (v[0] - R * w[1]) / scale, R * w[1] / scale


def oblique(quick: bool) -> CaseResult:
    psi = ([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0, 30.0] if quick
           else list(np.concatenate([np.linspace(0.0, 7.5, 16), np.linspace(8.0, 40.0, 17)])))
    res = np.array([_impact(p) for p in psi])
    psi = np.array(psi)
    psi2_th, om_th = theory.oblique_gross_sliding(psi)
    cmp = psi >= PSI_MIN
    err2 = float(np.max(np.abs(res[cmp, 0] - psi2_th[cmp])))
    err_w = float(np.max(np.abs(res[cmp, 1] - om_th[cmp])))
    angles = np.degrees(np.arctan(psi[cmp] * MU))
    grid = np.linspace(0.0, psi.max(), 200)
    g2, gw = theory.oblique_gross_sliding(grid)
    d_max = theory.hertz_delta_max(VN, ES, R, MASS)
    bound = 5 * d_max / (2 * R)
    tol = 1.1 * bound
    why = ("sliding throughout makes the tangential impulse exactly μ J_n; what is left is the "
           "lever arm r − δ/2 of the torque (docs/spec.md §5) instead of r, which lowers Ω "
           f"(and Ψ2 through rω) by at most 5·δ_max/(2r) = {bound:.2e} at v_n = {VN:g} m/s; "
           "tolerance 1.1 times that bound")
    shade = (PSI_MIN, float(psi.max()), "compared: gross sliding")
    return CaseResult(
        "oblique_impact", "Oblique impact of a sphere on a wall (Thornton / Chung & Ooi test 6)",
        "Ψ1 = 2v_t/(μ(1+e)v_n), Ψ2 = 2(v_x − rω)/(μ(1+e)v_n), Ω = 2rω/(μ(1+e)v_n). "
        "Rigid-body gross sliding (Maw et al. 1976): the tangential impulse is μ J_n, "
        "J_n = m(1+e)v_n, so Ψ2 = Ψ1 − 7 and Ω = 5 (solid sphere, I = (2/5)mr²), exact where the "
        f"contact slides all through the impact (Ψ1 ≥ 7). Compared only for Ψ1 ≥ {PSI_MIN:g} "
        f"(incident angles {angles.min():.0f}° to {angles.max():.0f}°); below, sticking and "
        "the tangential compliance decide (no closed form), and the line is drawn for reference.",
        "docs/spec.md §1, §5",
        [Check("Ψ2 in gross sliding", err2, tol, "max |Ψ2 − (Ψ1 − 7)|", why),
         Check("Ω in gross sliding", err_w, tol, "max |Ω − 5|", why)],
        [Panel("normalised incident angle Ψ1 (–)",
               "normalised tangential rebound velocity Ψ2 (–)", [
                   Series("theory: gross sliding Ψ2 = Ψ1 − 7", as_list(grid), as_list(g2),
                          "theory", "k-"),
                   Series("measured", as_list(psi), as_list(res[:, 0]), style="o")],
               "Oblique impact: contact-point rebound velocity", shade=shade),
         Panel("normalised incident angle Ψ1 (–)", "normalised rebound spin Ω (–)", [
             Series("theory: gross sliding Ω = 5", as_list(grid), as_list(gw), "theory", "k-"),
             Series("measured", as_list(psi), as_list(res[:, 1]), style="o")],
             "Oblique impact: rebound spin", shade=shade)],
        notes=f"r = 1 mm sphere on a plane wall of the same material, e = 1, μ = {MU:g}, "
              f"v_n = {VN:g} m/s, Δt = t_c/1000.")
