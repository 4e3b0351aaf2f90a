"""Rolling friction (contact-models.md §6): ``cdt`` and ``epsd2``, for pairs and walls.

    cdt:    τ_r = −μ_r · k_n δ · R* · ω_r/|ω_r|          (k_n δ: the elastic Hertz force)
    epsd2:  M ← M − k_t R*² ω_r Δt,  |M| ≤ μ_r R* |F_n,c|
ω_r = ω_i − ω_j less its component along n. Against a wall R* = r_i and ω_j = 0.
"""
import math

import numpy as np
import pytest

import jkrdem
from helpers import E, NU, RHO, e_star, make_sim, place_pair
from jkrdem.walls import PlaneWall

R = 1e-3
MASS = RHO * 4 / 3 * math.pi * R ** 3
INERTIA = 0.4 * MASS * R ** 2
G = 9.81


def rolling_sim(model: str, mu_r: float, *, e: float = 1.0, mu: float = 0.5, gamma=None,
                **kw):
    sim = make_sim(model, e=e, mu=mu, gamma=gamma, **kw)
    sim.set_property("coefficientRollingFriction", "peratomtypepair", [[mu_r]])
    return sim


def hertz_spring(delta: float, r_star: float, es: float) -> float:
    return 4.0 / 3.0 * es * math.sqrt(r_star * delta) * delta


@pytest.mark.parametrize("normal", ["hertz", "jkr"])
def test_cdt_pair_torque_is_mu_r_kn_delta_r_star(normal):
    """Two overlapping spheres (1 mm and 1.5 mm), sphere 1 spinning about z plus a spin about
    the normal (x): the rolling torque is −μ_r k_n δ R* ẑ on sphere 1 and the opposite on
    sphere 2, with k_n δ the *Hertz* force also for jkr (no adhesion), whatever the twist.
    Friction off (μ = 0, e = 1), so nothing else makes a torque. 1e-12 relative: the formula
    evaluated once."""
    mu_r, r1, r2, delta = 0.3, 1e-3, 1.5e-3, 2e-6
    sim = rolling_sim(f"model {normal} tangential history rolling_friction cdt", mu_r, mu=0.0,
                      gamma=0.05 if normal == "jkr" else None)
    place_pair(sim, r1, r2, gap=-delta)
    sim.state.omega[sim.state.index_of([1])[0]] = (5.0, 0.0, 2.0)
    sim.run(1)
    r_star = r1 * r2 / (r1 + r2)
    expected = -mu_r * hertz_spring(delta, r_star, e_star()) * r_star
    t = sim.extract("torque")
    assert t[0, 2] == pytest.approx(expected, rel=1e-12)
    assert t[1, 2] == pytest.approx(-expected, rel=1e-12)
    assert abs(t[0, 0]) + abs(t[0, 1]) < 1e-12 * abs(expected)


def test_cdt_sphere_rolling_on_a_plane_decelerates_at_the_predicted_rate():
    """A sphere rolling without slip on a plane wall (R* = r) under gravity. The cdt torque
    τ = μ_r k_n δ r with k_n δ = m g at rest on the plane, and the sticking friction force F at
    the lever ℓ = r − δ/2: m a = F, I a/ℓ = −F ℓ − τ, so
        a = −μ_r m g r ℓ / (I + m ℓ²)          (≈ −(5/7) μ_r g)
    The speed is fitted over 0.1 s (the tangential spring rings slightly about the rolling
    state). 1 % (the acceptance criterion); measured deviation 3e-6."""
    mu_r = 0.05
    sim = rolling_sim("model hertz tangential history rolling_friction cdt", mu_r, e=0.5,
                      boundary=("p", "p", "f"), lo=(-0.05, -0.05, -0.01), hi=(0.05, 0.05, 0.01))
    wall_es = E / (2 * (1 - NU ** 2))             # particle and wall both of type 1
    delta = (MASS * G / (4 / 3 * wall_es * math.sqrt(R))) ** (2 / 3)
    lever = R - delta / 2
    v0 = 0.05
    sim.add_particles([[0.0, 0.0, R - delta]], radius=R, density=RHO, v=[[v0, 0, 0]],
                      omega=[[0.0, v0 / lever, 0.0]])
    sim.add_fix(PlaneWall("floor", "model hertz tangential history rolling_friction cdt",
                          "zplane", 0.0, material_type=1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", G, (0, 0, -1)))
    sim.dt = 1e-5
    t, v = [], []
    for _ in range(100):
        sim.run(100)
        t.append(sim.time)
        v.append(sim.extract("v")[0, 0])
    slope = np.polyfit(t, v, 1)[0]
    expected = -mu_r * MASS * G * R * lever / (INERTIA + MASS * lever ** 2)
    assert v[-1] > 0.2 * v0                       # still rolling at the end of the fit
    assert slope == pytest.approx(expected, rel=0.01)


def test_epsd2_pair_spring_builds_then_caps():
    """epsd2 on a pair held at rest, sphere 1 turning at ω about z: the torque grows as
    k_r θ with k_r = k_t R*² (k_t = 8G*·sqrt(R*δ), hertz) and stops at μ_r R* |F_n,c|
    (F_n,c = k_n δ at rest). 1e-12 relative before the cap and at the cap."""
    mu_r, delta, w, dt = 0.02, 2e-6, 0.5, 1e-7
    sim = rolling_sim("model hertz tangential history rolling_friction epsd2", mu_r, mu=0.0)
    place_pair(sim, R, R, gap=-delta)
    sim.dt = dt
    sim.state.omega[sim.state.index_of([1])[0]] = (0.0, 0.0, w)
    r_star = R / 2
    g_star = 1.0 / (2 * 2 * (2 - NU) * (1 + NU) / E)
    kr = 8 * g_star * math.sqrt(r_star * delta) * r_star ** 2
    cap = mu_r * r_star * hertz_spring(delta, r_star, e_star())
    sim.run(100)
    assert sim.extract("torque")[0, 2] == pytest.approx(-kr * w * 100 * dt, rel=1e-12)
    steps = math.ceil(cap / (kr * w * dt)) + 10
    sim.run(steps)
    t = sim.extract("torque")
    assert t[0, 2] == pytest.approx(-cap, rel=1e-12)
    assert t[1, 2] == pytest.approx(cap, rel=1e-12)


@pytest.mark.parametrize("ratio, rolls", [(0.8, False), (1.25, True)])
def test_epsd2_holds_a_sphere_on_a_slope_below_its_rolling_limit(ratio, rolls):
    """A sphere on a plane wall under gravity tilted by θ (the same as tilting the plane). It
    can stay at rest while the gravity moment about the contact, m g sinθ·ℓ, is within the
    spring's cap μ_r r m g cosθ: tanθ ≤ μ_r r/ℓ ≈ μ_r (sliding friction μ = 0.8 holds it
    anyway). Below the limit (tanθ = 0.8 μ_r) the sphere only rocks on the springs' elastic
    deflection (measured at most 0.4 µm; bound 1 µm = r/1000) over 0.05 s. Above it
    (tanθ = 1.25 μ_r) it rolls away with the spring torque at its cap M = μ_r r m g cosθ:
    m a = m g sinθ − F, I a/ℓ = F ℓ − M, so a = g (sinθ − μ_r cosθ r/ℓ)/(1 + I/(m ℓ²)),
    fitted over the last 0.04 s (after the spring has loaded) within 1 % (measured 0.13 %)."""
    mu_r = 0.2
    theta = math.atan(ratio * mu_r)
    model = "model hertz tangential history rolling_friction epsd2"
    sim = rolling_sim(model, mu_r, e=0.5, mu=0.8, boundary=("p", "p", "f"),
                      lo=(-0.05, -0.05, -0.01), hi=(0.05, 0.05, 0.01))
    wall_es = E / (2 * (1 - NU ** 2))
    delta = (MASS * G * math.cos(theta) / (4 / 3 * wall_es * math.sqrt(R))) ** (2 / 3)
    lever = R - delta / 2
    sim.add_particles([[0.0, 0.0, R - delta]], radius=R, density=RHO)
    sim.add_fix(PlaneWall("floor", model, "zplane", 0.0, material_type=1))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", G, (math.sin(theta), 0, -math.cos(theta))))
    sim.dt = 1e-5
    t, x, v = [], [], []
    for _ in range(50):
        sim.run(100)
        t.append(sim.time)
        x.append(sim.extract("x")[0, 0])
        v.append(sim.extract("v")[0, 0])
    if rolls:
        a = G * (math.sin(theta) - mu_r * math.cos(theta) * R / lever) / (
            1 + INERTIA / (MASS * lever ** 2))
        assert np.polyfit(t[10:], v[10:], 1)[0] == pytest.approx(a, rel=0.01)
        assert x[-1] > 1e-4 and sim.extract("omega")[0, 1] > 0.0
    else:
        assert np.max(np.abs(x)) < 1e-3 * R
        assert abs(v[-1]) < 1e-3
