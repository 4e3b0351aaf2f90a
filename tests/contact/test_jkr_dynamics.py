"""JKR models in motion: conservation, pull-off, hysteresis, friction limit (spec §3, §4, §5)."""
import math

import numpy as np
import pytest

import jkrdem
from helpers import (RHO, W, JKRTheory, e_star, impact, make_sim, normal_force_on_1, place_pair,
                     set_gap)

ES = e_star()
R1 = 1e-3


@pytest.mark.parametrize("v,dt", [(1e-3, 2e-9), (1.0, 1e-7)])
def test_simplified_jkr_is_conservative(v, dt):
    """e = 1: the force depends on δ alone, so the rebound speed equals the impact speed.

    The one discretisation error is where the force jumps by F_j = (8/9)F_c at δ = 0: velocity
    Verlet applies it up to half a step early or late at each of the two crossings, so
    |ΔKE| ≤ F_j·v·Δt and |Δe| ≤ F_j·v·Δt/(2 KE). We assert the bound is below 1e-4 for the Δt
    chosen (8e-5 at 1 mm/s, 3e-6 at 1 m/s), then that e = 1 within 1e-4."""
    th = JKRTheory(W, ES, R1 / 2)
    m_star = 0.5 * RHO * 4 / 3 * math.pi * R1 ** 3
    bound = (8 / 9) * th.Fc * v * dt / (2 * 0.5 * m_star * v ** 2)
    assert bound < 1e-4
    e, ended = impact("model jkr tangential history", v, dt, max_steps=1_000_000,
                      chunk=5000)
    assert ended
    assert e == pytest.approx(1.0, abs=1e-4)


def test_simplified_jkr_friction_limit_uses_hertz_force():
    """A sphere held at a fixed overlap on a wall and dragged sideways slides with
    |F_t| = μ·k_nδ (the Hertz force), not μ·|F_JKR|."""
    mu, r = 0.5, R1
    sim = make_sim("model jkr tangential history", mu=mu)
    th = JKRTheory(W, ES, r)
    delta = 2.0 * th.delta_c
    sim.add_particles([[0.0, 0.0, r - delta]], radius=r, density=RHO, v=[[0.05, 0, 0]])
    sim.add_fix(jkrdem.PlaneWall("floor", "model jkr tangential history", "zplane", 0.0, 1))
    sim.dt = 1e-6
    sim.run(2000)        # no integrator: the sphere keeps its place and its velocity
    f = sim.extract("f")[0]
    f_hertz = 4.0 / 3.0 * ES * math.sqrt(r * delta) * delta
    f_jkr = float(th.force(th.a_hat_of_delta(delta)))
    assert math.hypot(f[0], f[1]) == pytest.approx(mu * f_hertz, rel=1e-12)
    assert abs(mu * abs(f_jkr) - mu * f_hertz) > 0.1 * mu * f_hertz   # the two really differ
    assert f[2] == pytest.approx(f_jkr, abs=1e-8 * th.Fc)


def test_jkr_general_thornton_friction_limit():
    """jkr/general defaults to frictionLimit thornton: |F_t| = μ·|F_JKR + 2F_c|."""
    mu, r = 0.5, R1
    sim = make_sim("model jkr/general tangential history", mu=mu)
    th = JKRTheory(W, ES, r)
    delta = 0.5 * th.delta_c
    sim.add_particles([[0.0, 0.0, r - delta]], radius=r, density=RHO, v=[[0.05, 0, 0]])
    sim.add_fix(jkrdem.PlaneWall("floor", "model jkr/general", "zplane", 0.0, 1))
    sim.dt = 1e-6
    sim.run(2000)
    f = sim.extract("f")[0]
    f_jkr = float(th.force(th.a_hat_of_delta(delta)))
    assert math.hypot(f[0], f[1]) == pytest.approx(mu * abs(f_jkr + 2 * th.Fc), rel=1e-10)


@pytest.mark.parametrize("break_at,ratio", [("critical", 1.0), ("pulloff", 0.480750)])
def test_quasi_static_separation(break_at, ratio):
    """Displacement-controlled pull-off in steps of 1e-3·δ_c: the largest tension is F_c
    (flat maximum, so the step size costs < 1e-6) and the contact breaks within one step of
    −δ_c (critical) or −0.48075·δ_c (pulloff, spec's 5 digits)."""
    r = R1
    th = JKRTheory(W, ES, r / 2)
    sim = make_sim(f"model jkr/general tangential history settings breakAt {break_at}")
    place_pair(sim, r, r, gap=-0.5 * th.delta_c)
    step = 1e-3 * th.delta_c
    forces, deltas = [], []
    for delta in np.arange(0.5 * th.delta_c, -1.2 * th.delta_c, -step):
        set_gap(sim, r, r, -delta)
        sim.run(1)
        forces.append(normal_force_on_1(sim))
        deltas.append(delta)
    forces, deltas = np.array(forces), np.array(deltas)
    attached = forces != 0.0
    assert attached[0] and not attached[-1]
    broke_at = deltas[np.argmin(attached)]            # first δ without force
    last = deltas[np.argmin(attached) - 1]
    assert np.all(attached[: np.argmin(attached)]) and not np.any(attached[np.argmin(attached):])
    assert broke_at < -ratio * th.delta_c * (1 - 1e-5) + 1e-30
    assert last >= -ratio * th.delta_c * (1 + 1e-5) - step
    assert -forces.min() == pytest.approx(th.Fc, rel=5e-3)
    if break_at == "critical":
        assert -forces.min() == pytest.approx(th.Fc, rel=1e-5)


def _sticking_velocity(r=R1):
    th = JKRTheory(W, ES, r / 2)
    m_star = 0.5 * RHO * 4 / 3 * math.pi * r ** 3
    work = 0.93550 * th.Fc * th.delta_c      # energy lost per impact (spec §4)
    return math.sqrt(2 * work / m_star)


@pytest.mark.parametrize("factor", [1.2, 2.0, 10.0])
def test_jkr_general_restitution_curve(factor):
    """e(v) = sqrt(1 − (v_s/v)²) within 0.005. Δt = 2e-8 s resolves δ_c (9e-7 m) in > 500 steps
    at 10 v_s, so the break and touch jumps cost < 1e-3 in e."""
    vs = _sticking_velocity()
    e, ended = impact("model jkr/general tangential history", factor * vs, 2e-8)
    assert ended
    assert e == pytest.approx(math.sqrt(1 - 1 / factor ** 2), abs=5e-3)


def test_jkr_general_sticks_below_sticking_velocity():
    """At 0.8 v_s the rebound energy cannot pay for the neck: after 3 ms (several contact
    times) the pair is still in contact, and never separated."""
    vs = _sticking_velocity()
    e, ended = impact("model jkr/general tangential history", 0.8 * vs, 5e-8,
                      max_steps=60_000, chunk=2000)
    assert not ended


def test_contact_flag_survives_forced_rebuilds_in_the_neck():
    """A pair held in the neck (δ = −0.5 δ_c) with 60 other particles, periodic box, the rows
    shuffled and the list rebuilt (neigh_modify check no) 1000 times: the flag and the neck
    force survive every rebuild."""
    r = R1
    th = JKRTheory(W, ES, r / 2)
    sim = make_sim("model jkr/general tangential history", boundary=("p", "p", "p"),
                   lo=(-0.01, -0.01, -0.01), hi=(0.01, 0.01, 0.01))
    place_pair(sim, r, r, gap=-0.5 * th.delta_c)
    rng = np.random.default_rng(7)
    others = rng.uniform(-0.009, 0.009, size=(400, 3))
    others = others[np.linalg.norm(others, axis=1) > 0.006][:60]
    others = others[np.min(np.linalg.norm(others[:, None] - others[None], axis=2)
                           + np.eye(len(others)), axis=1) > 2.1 * r]
    sim.add_particles(others, radius=r, density=RHO)
    sim.run(1)                                        # δ > 0: the flag is set
    set_gap(sim, r, r, 0.5 * th.delta_c)              # into the neck
    sim.neighbor.check = False
    expected = float(th.force(th.a_hat_of_delta(-0.5 * th.delta_c)))
    builds = sim.neighbor.builds
    for _ in range(1000):
        sim.state.permute(rng.permutation(sim.state.n))
        sim.run(1)
        assert normal_force_on_1(sim) == pytest.approx(expected, abs=1e-8 * th.Fc)
    assert sim.neighbor.builds - builds >= 2000       # setup build + one per step
    assert sim.contact_stats()["neck_contacts"] == 1
