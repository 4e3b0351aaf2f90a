"""Rolling-resistance cases (docs/spec.md §6), a sphere on a plane wall (R* = r, ω_wall = 0):
    cdt:    τ_r = −μ_r k_n δ R* ω_r/|ω_r|        (k_n δ: the elastic Hertz force)
    epsd2:  M += k_r ω_r Δt, k_r = k_t R*², |M| ≤ μ_r R* |F_n,c|   (no dashpot)."""
from __future__ import annotations

import math

import numpy as np

import jkrdem

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import ES, GS, HERTZ, INERTIA, MASS, R, RHO, fit_slope, make_sim, rel

G = 9.81
CDT = f"{HERTZ} rolling_friction cdt"
EPSD2 = f"{HERTZ} rolling_friction epsd2"


def _on_plane(model: str, mu_r: float, *, e=0.5, mu=0.5, delta=0.0, v=(0, 0, 0), w=(0, 0, 0)):
    sim = make_sim(model, e=e, mu=mu, gamma=None, boundary=("p", "p", "f"),
                   lo=(-0.05, -0.05, -0.01), hi=(0.05, 0.05, 0.01),
                   props={"coefficientRollingFriction": ("peratomtypepair", [[mu_r]])})
    sim.add_particles([[0.0, 0.0, R - delta]], radius=R, density=RHO, v=[list(v)], omega=[list(w)])
    sim.add_fix(jkrdem.PlaneWall("floor", model, "zplane", 0.0, material_type=1))
    return sim


def _rest_overlap(load: float) -> float:
    return (load / (4 / 3 * ES * math.sqrt(R))) ** (2 / 3)


def _roll(mu_r: float, v0: float):
    """(t, v, a_theory) of a sphere set rolling without slip at v0 on the plane, 0.1 s."""
    delta = _rest_overlap(MASS * G)
    lever = R - delta / 2
    sim = _on_plane(CDT, mu_r, delta=delta, v=(v0, 0, 0), w=(0, v0 / lever, 0))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", G, (0, 0, -1)))
    sim.dt = 1e-5
    t, v = [0.0], [v0]
    for _ in range(100):
        sim.run(100)
        t.append(sim.time)
        v.append(float(sim.extract("v")[0, 0]))
    return t, v, theory.cdt_deceleration(mu_r, G, MASS, INERTIA, R, lever)


def cdt(quick: bool) -> CaseResult:
    runs = [(0.05, 0.05)] if quick else [(0.02, 0.1), (0.05, 0.1), (0.1, 0.1)]
    checks, series = [], []
    for k, (mu_r, v0) in enumerate(runs):
        t, v, a = _roll(mu_r, v0)
        checks.append(Check(f"deceleration, μ_r = {mu_r:g}", rel(fit_slope(t, v), a), 0.01,
                            "|a_fit/a − 1|",
                            "the speed is fitted over 0.1 s, while the sphere still rolls; the "
                            "tangential spring rings slightly about the rolling state "
                            "(measured deviation ~3e-6); 1 % is the acceptance criterion"))
        series.append(Series(f"theory: v0 + a t, μ_r = {mu_r:g}", [0.0, t[-1]],
                             [v0, v0 + a * t[-1]], "theory", f"C{k}-"))
        series.append(Series(f"measured, μ_r = {mu_r:g}", as_list(t), as_list(v),
                             style=f"C{k}o"))
    return CaseResult(
        "rolling_cdt", "Rolling resistance cdt: deceleration of a rolling sphere",
        "τ_r = −μ_r k_nδ R* ω_r/|ω_r| with k_nδ = mg at rest on the plane; with the sticking "
        "friction F at the lever ℓ = r − δ/2: m a = F, I a/ℓ = −Fℓ − τ_r, so "
        "a = −μ_r m g r ℓ/(I + mℓ²) ≈ −(5/7)μ_r g.", "docs/spec.md §6", checks,
        [Panel("time t (s)", "speed v_x (m/s)", series, "cdt: a sphere rolling to rest")],
        notes="r = 1 mm sphere on a plane, rolling without slip at the start, Δt = 1e-5 s; "
              + ", ".join(f"μ_r = {m:g} from v0 = {v:g} m/s" for m, v in runs) + ".")


def _spring(mu_r: float):
    """A sphere held at overlap δ (no integrator) turning at ω about y: the torque vs angle."""
    delta, w, dt = 2e-6, 0.5, 1e-7
    sim = _on_plane(EPSD2, mu_r, mu=0.0, delta=delta, w=(0, w, 0))
    sim.dt = dt
    kr = 8 * GS * math.sqrt(R * delta) * R ** 2
    cap = mu_r * R * theory.hertz_force(delta, ES, R)
    n_cap = cap / (kr * w * dt)
    angle, torque = [], []
    for _ in range(40):
        sim.run(max(1, int(n_cap / 25)))
        angle.append(w * sim.step * dt)
        torque.append(abs(float(sim.extract("torque")[0, 1])))
    return np.array(angle), np.array(torque), kr, cap


def _slope(mu_r: float, ratio: float):
    theta = math.atan(ratio * mu_r)
    delta = _rest_overlap(MASS * G * math.cos(theta))
    sim = _on_plane(EPSD2, mu_r, mu=0.8, delta=delta)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", G, (math.sin(theta), 0, -math.cos(theta))))
    sim.dt = 1e-5
    t, x, v = [], [], []
    for _ in range(50):
        sim.run(100)
        t.append(sim.time)
        x.append(float(sim.extract("x")[0, 0]))
        v.append(float(sim.extract("v")[0, 0]))
    lever = R - delta / 2
    return theta, np.array(t), np.array(x), np.array(v), lever


def epsd2(quick: bool) -> CaseResult:
    mu_r = 0.2
    angle, torque, kr, cap = _spring(mu_r)
    th_torque = np.minimum(kr * angle, cap)
    err_spring = float(np.max(np.abs(torque - th_torque)) / cap)
    _, t_h, x_h, _, _ = _slope(mu_r, 0.8)
    theta, t_r, x_r, v_r, lever = _slope(mu_r, 1.25)
    a = theory.epsd2_roll_acceleration(theta, mu_r, G, MASS, INERTIA, R, lever)
    err_roll = rel(fit_slope(t_r[10:], v_r[10:]), a)
    held = float(np.max(np.abs(x_h)))
    tt = np.linspace(0.0, t_r[-1], 50)
    t0 = t_r[10] - v_r[10] / a                 # the fitted line's start, for the drawing
    return CaseResult(
        "rolling_epsd2", "Rolling resistance epsd2: spring cap, slope hold and roll",
        "M grows as k_r θ_r (k_r = k_t R*², k_t = 8G* sqrt(R*δ)) up to μ_r R* k_nδ. On a slope θ "
        "the sphere is held while tanθ ≤ μ_r r/ℓ; above, it rolls with the torque at its cap: "
        "a = g(sinθ − μ_r cosθ r/ℓ)/(1 + I/(mℓ²)).", "docs/spec.md §6",
        [Check("spring torque and cap", err_spring, 1e-9, "max |M − min(k_r θ, cap)|/cap",
               "the torque is a sum of exact increments k_r ω Δt: only round-off"),
         Check("held at tanθ = 0.8 μ_r: largest displacement", held, 1e-3 * R,
               "max |x| (m)", "the sphere only rocks on the springs' elastic deflection "
               "(measured ≤ 0.4 µm); bound r/1000 over 0.05 s"),
         Check("rolls at tanθ = 1.25 μ_r: acceleration", err_roll, 0.01, "|a_fit/a − 1|",
               "fitted over the last 0.04 s, after the spring has loaded (measured 0.13 %); "
               "1 % is the acceptance criterion")],
        [Panel("rolling angle θ_r (rad)", "rolling torque |M| (N·m)", [
            Series("theory: min(k_r θ_r, μ_r R* k_nδ)", as_list(angle), as_list(th_torque),
                   "theory", "k-"),
            Series("measured", as_list(angle), as_list(torque), style="o")],
            "epsd2: spring and cap"),
         Panel("time t (s)", "displacement down the slope x (m)", [
             Series("theory: held (x = 0)", [0.0, t_h[-1]], [0.0, 0.0], "theory", "k--"),
             Series("theory: rolling, ½a(t − t0)²", as_list(tt),
                    as_list(0.5 * a * np.clip(tt - t0, 0, None) ** 2), "theory", "k-"),
             Series("measured, tanθ = 0.8 μ_r", as_list(t_h), as_list(x_h), style="s"),
             Series("measured, tanθ = 1.25 μ_r", as_list(t_r), as_list(x_r), style="o")],
             "epsd2: sphere on a slope")],
        notes=f"r = 1 mm sphere, μ_r = {mu_r:g}, μ = 0.8 on the slope; the spring test holds "
              "δ = 2 µm with μ = 0 (nothing else makes a torque).")
