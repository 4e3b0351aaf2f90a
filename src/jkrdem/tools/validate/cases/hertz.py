"""Hertz cases (docs/spec.md §1): the restitution of the LIGGGHTS dashpot is the input e at
every impact speed, and an undamped impact lasts the Hertz contact time."""
from __future__ import annotations

import math

import numpy as np

import jkrdem

from .. import theory
from ..result import CaseResult, Check, Panel, Series, as_list
from ._setup import ES, HERTZ, MASS, R, Recorder, make_sim, place_pair

R_STAR, M_STAR = R / 2, MASS / 2
STEPS = 5000           # per contact time in the contact-time case: resolves it to 2/STEPS


def _t_c(v):
    return theory.hertz_contact_time(v, ES, R_STAR, M_STAR)


def head_on(e: float, v: float, steps_per_contact: int, record: bool = False):
    """Two spheres 1 nm apart closing at v, run through one contact (1.25 t_c): returns the
    restitution and the recorded force on sphere 1 at every step."""
    t_c = _t_c(v)
    sim = make_sim(HERTZ, e=e, gamma=None)
    place_pair(sim, R, R, gap=1e-9, v_rel=v)
    sim.add_fix(jkrdem.NVESphere("nve"))
    rec = sim.add_fix(Recorder()) if record else None
    sim.dt = t_c / steps_per_contact
    sim.run(int(math.ceil(1.25 * t_c / sim.dt)) + 10)
    x, vel = sim.extract("x"), sim.extract("v")
    if np.linalg.norm(x[0] - x[1]) <= 2 * R:
        return math.nan, rec, sim.dt
    return (vel[1, 0] - vel[0, 0]) / v, rec, sim.dt


def restitution(quick: bool) -> CaseResult:
    speeds = [0.01, 0.1, 1.0] if quick else list(np.geomspace(0.003, 3.0, 10))
    es = [0.3, 0.5, 0.9]
    series, worst = [], 0.0
    for k, e in enumerate(es):
        measured = [head_on(e, v, 500)[0] for v in speeds]
        worst = max(worst, float(np.max(np.abs(np.array(measured) - e))))
        series.append(Series(f"theory: e = {e:g}", [speeds[0], speeds[-1]], [e, e], "theory",
                             f"C{k}-"))
        series.append(Series(f"measured, input e = {e:g}", as_list(speeds), as_list(measured),
                             style=f"C{k}o"))
    return CaseResult(
        "hertz_restitution", "Hertz restitution vs impact speed",
        "Hertz spring k_n = (4/3)E*sqrt(R*δ) with the dashpot γ_n = −2 sqrt(5/6) β "
        "sqrt(S_n m*), S_n = 2E*sqrt(R*δ), β = ln e/sqrt(ln²e + π²): a head-on impact "
        "rebounds with the input e at every speed.", "docs/spec.md §1",
        [Check("restitution = input e", worst, 1e-3, "max |e_measured − e|",
               "exact in continuous time; velocity Verlet at 500 steps per contact leaves "
               "2e-5 to 3e-4 (largest for e = 0.3 at low speed); a wrong β, γ_n factor or m* "
               "moves e by more than 1e-3")],
        [Panel("relative impact speed v (m/s)", "coefficient of restitution e (–)", series,
               "Hertz: restitution independent of speed", xlog=True, legend="center right")],
        notes="Two r = 1 mm spheres, E = 10 MPa, ν = 0.25, Δt = t_c/500.")


def contact_time(quick: bool) -> CaseResult:
    speeds = [0.01, 0.1, 1.0] if quick else list(np.geomspace(0.01, 3.0, 8))
    t_meas, f_meas, f_theory = [], [], []
    for v in speeds:
        _, rec, dt = head_on(1.0, v, STEPS, record=True)
        fx = np.abs(np.array(rec.f)[:, 0])
        t_meas.append(np.count_nonzero(fx) * dt)
        f_meas.append(fx.max())
        f_theory.append(theory.hertz_force(theory.hertz_delta_max(v, ES, R_STAR, M_STAR),
                                           ES, R_STAR))
    t_th = [_t_c(v) for v in speeds]
    err_t = max(abs(a / b - 1) for a, b in zip(t_meas, t_th))
    err_f = max(abs(a / b - 1) for a, b in zip(f_meas, f_theory))
    grid = np.geomspace(speeds[0], speeds[-1], 50)
    return CaseResult(
        "hertz_contact_time", "Hertz contact time and peak force",
        "Undamped Hertz impact (e = 1): δ_max = (15 m* v²/(16 E* sqrt(R*)))^(2/5), "
        "t_c = 2.9432 δ_max/v, F_max = (4/3)E* sqrt(R*) δ_max^(3/2).", "docs/spec.md §1",
        [Check("contact time", err_t, 1e-3, "max |t_c/t_theory − 1|",
               "counting whole steps resolves the duration to 2Δt = 0.04 % of t_c (Δt = t_c/5000); "
               "a 1 % error in k_n moves t_c by 0.4 %"),
         Check("peak force", err_f, 1e-4, "max |F_max/F_theory − 1|",
               "sampling the peak at 5000 steps per contact misses it by ~(π/5000)²/2 ≈ 2e-7 and "
               "velocity Verlet's O(Δt²) error in δ_max is smaller still; a 1 % error in k_n "
               "moves F_max by 0.4 %")],
        [Panel("relative impact speed v (m/s)", "contact time t_c (s)", [
            Series("theory: 2.9432 δ_max/v", as_list(grid), as_list([_t_c(v) for v in grid]),
                   "theory", "k-"),
            Series("measured", as_list(speeds), as_list(t_meas), style="o")],
            "Hertz: contact time", xlog=True, ylog=True),
         Panel("relative impact speed v (m/s)", "peak normal force F_max (N)", [
             Series("theory: (4/3)E* sqrt(R*) δ_max^1.5", as_list(grid), as_list(
                 [theory.hertz_force(theory.hertz_delta_max(v, ES, R_STAR, M_STAR), ES, R_STAR)
                  for v in grid]), "theory", "k-"),
             Series("measured", as_list(speeds), as_list(f_meas), style="o")],
             "Hertz: peak force", xlog=True, ylog=True)],
        notes=f"Two r = 1 mm spheres, e = 1, Δt = t_c/{STEPS}.")
