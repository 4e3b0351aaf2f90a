"""Hertz normal model + history tangential model against closed-form theory (spec §0, §1, §5).

Every expected value here is computed in the test from the spec's formulas (E*, R*, m*, the
Hertz maximum overlap and contact time), never taken from the engine's own helpers.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from jkrdem import NVESphere, PlaneWall, Simulation
from jkrdem.integrate.fixes import Fix

E_YOUNG = 1e7
NU = 0.25
RADIUS = 1e-3
DENSITY = 2500.0
MU_DEFAULT = 0.5
HERTZ_TIME = 2.9432          # t_c = 2.9432 δ_max / v = 2 δ_max/v ∫_0^1 dx / sqrt(1 − x^(5/2))
MODEL = "model hertz tangential history"

MASS = DENSITY * 4.0 / 3.0 * math.pi * RADIUS ** 3
INERTIA = 0.4 * MASS * RADIUS ** 2
# spec §0 mixing, computed here independently of jkrdem.contact.coefficients
E_STAR = 1.0 / (2.0 * (1.0 - NU ** 2) / E_YOUNG)     # two particles of the same material
E_STAR_WALL = E_STAR                                 # the wall uses material type 1 as well
R_PAIR, M_PAIR = RADIUS / 2.0, MASS / 2.0            # R* = r_i r_j/(r_i + r_j), m* likewise
R_WALL, M_WALL = RADIUS, MASS                        # particle–wall: R* = r_i, m* = m_i


def delta_max(v, e_star=E_STAR, r_star=R_PAIR, m_star=M_PAIR):
    """Maximum overlap of an undamped Hertz impact at relative normal speed v."""
    return (15.0 * m_star * v ** 2 / (16.0 * e_star * math.sqrt(r_star))) ** 0.4


def contact_time(v, **kw):
    return HERTZ_TIME * delta_max(v, **kw) / v


class Recorder(Fix):
    """Records, at every real step (not the set-up evaluation), the force on, and position of,
    the particle with id ``pid`` as the integrator will use them."""

    def __init__(self, pid=1):
        super().__init__("recorder")
        self.pid = pid
        self.f = []
        self.x = []

    def post_force(self, sim, update):
        if not update:
            return
        s = sim.state
        row = int(np.flatnonzero(s.id == self.pid)[0])
        self.f.append(s.f[row].copy())
        self.x.append(s.x[row].copy())


def make_sim(e, mu=MU_DEFAULT, model=MODEL, box=0.02):
    sim = Simulation("si", quiet=True)
    sim.create_box((-box, -box, -box), (box, box, box), ntypes=1, boundary=("f", "f", "f"))
    sim.set_property("youngsModulus", "peratomtype", [E_YOUNG])
    sim.set_property("poissonsRatio", "peratomtype", [NU])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[e]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[mu]])
    sim.set_pair_model(model)
    return sim


def head_on(e, v, dt, gap=1e-9, model=MODEL, record=False):
    """Two equal spheres on the x axis, sphere 1 at −x moving +v/2, sphere 2 at +x moving −v/2."""
    sim = make_sim(e, model=model)
    c = RADIUS + 0.5 * gap
    sim.add_particles([[-c, 0, 0], [c, 0, 0]], radius=RADIUS, density=DENSITY,
                      v=[[0.5 * v, 0, 0], [-0.5 * v, 0, 0]])
    sim.add_fix(NVESphere("nve"))
    rec = sim.add_fix(Recorder(1)) if record else None
    sim.dt = dt
    return sim, rec


def run_through_contact(sim, t_c, gap=1e-9, v=None):
    """One run (a single set-up: every ``run`` re-evaluates forces at set-up, as LAMMPS does)
    long enough to close the gap and go through a contact of duration t_c, plus a margin;
    then check the spheres are apart, so the velocities are final."""
    approach = gap / v if v else 0.0
    sim.run(int(math.ceil((approach + 1.25 * t_c) / sim.dt)) + 10)
    x = sim.extract("x")
    assert np.linalg.norm(x[0] - x[1]) > 2.0 * RADIUS, "the contact did not end"


@pytest.mark.parametrize("e", [0.3, 0.5, 0.9])
@pytest.mark.parametrize("v", [0.01, 0.1, 1.0])
def test_head_on_restitution_independent_of_speed(e, v):
    dt = contact_time(v) / 500.0
    sim, _ = head_on(e, v, dt)
    run_through_contact(sim, contact_time(v))
    vel = sim.extract("v")
    separation = vel[1, 0] - vel[0, 0]
    # 1e-3: the dashpot of spec §1 gives exactly e in continuous time; what remains is the
    # Verlet discretisation error at 500 steps per contact (measured 2e-5 to 3e-4, largest for
    # e = 0.3 at 0.01 m/s); a wrong β, γ_n factor or m* moves e by more than 1e-3.
    assert separation / v == pytest.approx(e, abs=1e-3)
    # no motion off the axis and momentum zero: guards against a wrong normal
    assert np.all(vel[:, 1:] == 0.0)
    assert abs(vel[0, 0] + vel[1, 0]) < 1e-12 * v


def test_liggghts_reference_value():
    # LIGGGHTS-PUBLIC 3.8: e = 0.5, relative speed 0.1 m/s, dt = 1e-7, 10 µm gap -> final vx of
    # sphere 1 = -0.024999251994042758. 1e-12 absolute: only round-off differences (the
    # operation order of a re-implementation) are allowed; a different dashpot, lever arm or
    # integrator order changes the 6th digit.
    sim, _ = head_on(0.5, 0.1, 1e-7, gap=1e-5)
    run_through_contact(sim, contact_time(0.1), gap=1e-5, v=0.1)
    assert sim.extract("v")[0, 0] == pytest.approx(-0.024999251994042758, abs=1e-12)


@pytest.mark.parametrize("v", [0.1, 1.0])
def test_elastic_peak_force_and_contact_time(v):
    t_c = contact_time(v)
    dt = t_c / 1000.0
    sim, rec = head_on(1.0, v, dt, record=True)
    run_through_contact(sim, t_c)
    fx = np.abs(np.array(rec.f)[:, 0])
    d_max = delta_max(v)
    f_peak = 4.0 / 3.0 * E_STAR * math.sqrt(R_PAIR) * d_max ** 1.5
    # 1%: sampling the peak at 1000 steps per contact misses it by ~(π/1000)² ≈ 1e-5, and
    # e = 1 (β = 0) makes the impact exactly Hertzian; 1% still catches a wrong E*, R* or factor.
    assert fx.max() == pytest.approx(f_peak, rel=1e-2)
    # 1%: counting whole steps resolves the duration to ~2 dt = 0.2% of t_c.
    assert np.count_nonzero(fx) * dt == pytest.approx(t_c, rel=1e-2)
    vel = sim.extract("v")
    # elastic: the separation speed equals the approach speed (1e-6: Verlet error at 1000
    # steps per contact, measured ~1e-8)
    assert (vel[1, 0] - vel[0, 0]) / v == pytest.approx(1.0, abs=1e-6)


def angular_momentum(sim, about=(0.0, 0.0, 0.0)):
    x = sim.extract("x") - np.asarray(about)
    v = sim.extract("v")
    m = sim.extract("mass")
    r = sim.extract("radius")
    w = sim.extract("omega")
    inertia = 0.4 * m * r ** 2
    lin = np.cross(x, v) * m[:, None]
    spin = w * inertia[:, None]
    scale = np.sum(m * np.linalg.norm(x, axis=1) * np.linalg.norm(v, axis=1)) + \
        np.sum(inertia * np.linalg.norm(w, axis=1))
    return lin.sum(axis=0) + spin.sum(axis=0), scale


def test_oblique_pair_conserves_momentum_and_angular_momentum():
    e, mu = 0.5, 0.3
    sim = make_sim(e, mu=mu)
    c = RADIUS + 0.5e-9
    # relative velocity: normal 0.2 m/s (along x) plus tangential 0.1 (y) and 0.05 (z);
    # spins on all axes so every cross-product term is exercised
    v1 = np.array([0.1, 0.05, -0.02])
    v2 = np.array([-0.1, -0.05, 0.03])
    w1 = np.array([3.0, -20.0, 40.0])
    w2 = np.array([-10.0, 5.0, 25.0])
    sim.add_particles([[-c, 0.0, 0.0], [c, 0.0, 0.0]], radius=RADIUS, density=DENSITY,
                      v=[v1, v2], omega=[w1, w2])
    sim.add_fix(NVESphere("nve"))
    sim.dt = contact_time(0.2) / 500.0
    sim.run(0)
    p0 = (sim.extract("v") * sim.extract("mass")[:, None]).sum(axis=0)
    p_scale = np.sum(sim.extract("mass") * np.linalg.norm(sim.extract("v"), axis=1))
    l0, l_scale = angular_momentum(sim)
    for _ in range(5):                       # checked during the contact too, not only after
        sim.run(200)
        p = (sim.extract("v") * sim.extract("mass")[:, None]).sum(axis=0)
        l, _ = angular_momentum(sim)
        # 1e-12 relative to Σ m|v| (and Σ m|x||v| + Σ I|ω|): each pair's forces are equal and
        # opposite and its torques satisfy Σ τ + Σ x × F = 0 exactly (lever arms r − δ/2 sum
        # to the centre distance), so only round-off (~1e-16 per step) remains.
        assert np.all(np.abs(p - p0) <= 1e-12 * p_scale)
        assert np.all(np.abs(l - l0) <= 1e-12 * l_scale)
    x = sim.extract("x")
    assert np.linalg.norm(x[0] - x[1]) > 2.0 * RADIUS      # the contact is over
    vel = sim.extract("v")
    assert vel[1, 0] - vel[0, 0] > 0.0                     # they bounced
    # non-trivial: friction changed the spins. A sliding contact would change each spin by
    # ℓ μ J_n / I with J_n = m*(1+e) v_n; require at least 10% of that.
    dw = np.linalg.norm(sim.extract("omega") - np.array([w1, w2]), axis=1)
    scale = RADIUS * mu * M_PAIR * (1 + e) * 0.2 / INERTIA
    assert np.all(dw > 0.1 * scale)


def test_sphere_wall_oblique_angular_momentum_and_restitution():
    e, mu = 0.5, 0.3
    vn, vt = 0.1, 0.3
    sim = make_sim(e, mu=mu)
    sim.add_particles([[0.0, 0.0, RADIUS + 1e-9]], radius=RADIUS, density=DENSITY,
                      v=[[vt, 0.0, -vn]])
    sim.add_fix(PlaneWall("floor", MODEL, "zplane", 0.0, material_type=1))
    sim.add_fix(NVESphere("nve"))
    rec = sim.add_fix(Recorder(1))
    t_c = contact_time(vn, e_star=E_STAR_WALL, r_star=R_WALL, m_star=M_WALL)
    sim.dt = t_c / 1000.0

    def l_contact():
        # Angular momentum about the contact point at the instants the contact begins and ends
        # (centre at height r above the plane): L = m (x − p) × v + I ω with x − p = r ẑ.
        # Between those instants:
        #   dL/dt = m ż ẑ×v + z ẑ×F + τ,  z = r − δ,  τ = −(r − δ/2) ẑ × F_t (LIGGGHTS lever)
        # and ∫ m ż v_t dt = ∫ δ F_t dt (by parts), so ΔL = ẑ × ∫ (δ/2) F_t dt: the mismatch of
        # the lever arm r − δ/2 with the centre-to-plane distance r − δ (δ/2) times the
        # tangential impulse. Hence |ΔL| ≤ (δ_max/2) ∫|F_t| dt ≤ (δ_max/2) m |Δv_t| and
        # |ΔL|/|L| < δ_max/r. (About the *fixed* initial contact point L is not conserved even
        # in theory: the sphere slides X ≈ v_t t_c during the contact, so the normal force acts
        # off that point and afterwards m X v_z adds ~ e·2.94·δ_max/r relative.)
        v = sim.extract("v")[0]
        w = sim.extract("omega")[0]
        return MASS * np.cross([0.0, 0.0, RADIUS], v) + INERTIA * w

    sim.run(0)
    l0 = l_contact()
    v0 = sim.extract("v")[0].copy()
    sim.run(int(1.25 * t_c / sim.dt))
    assert sim.extract("x")[0, 2] > RADIUS     # contact over: v and ω no longer change
    l1 = l_contact()
    v1 = sim.extract("v")[0]
    d_max = delta_max(vn, e_star=E_STAR_WALL, r_star=R_WALL, m_star=M_WALL)
    assert np.linalg.norm(l1 - l0) < d_max / RADIUS * np.linalg.norm(l0)
    # normal restitution (1e-3 as for the pair: Verlet error at 1000 steps per contact)
    assert -v1[2] / v0[2] == pytest.approx(e, abs=1e-3)
    # Friction acted. (Not simply μ J_n: spec §5 tests Coulomb on the elastic part only, so
    # while a forming or ending contact sticks the dashpot γ_t v_t can exceed μ|F_n|.)
    f = np.array(rec.f)
    assert v0[0] - v1[0] > 0.5 * mu * (1 + e) * vn
    # the friction at the bottom, along −x, spins the sphere up about +y (towards rolling)
    assert sim.extract("omega")[0, 1] > 0.0
    # Sharper: ΔL equals ẑ × Σ (δ/2) F_t dt from the recorded steps. 1%: the sum is a
    # quadrature of the integral above (1000 points; measured agreement ~1e-8). A lever arm
    # r − δ would double ΔL, a lever arm r would make it zero.
    z = np.array(rec.x)[:, 2]
    delta = np.clip(RADIUS - z, 0.0, None)
    predicted = np.cross([0.0, 0.0, 1.0], np.sum(0.5 * delta[:, None] * f * sim.dt, axis=0)
                         * np.array([1.0, 1.0, 0.0]))
    assert abs(predicted[1]) > 0.0
    assert (l1 - l0)[1] == pytest.approx(predicted[1], rel=1e-2)


def test_limit_force_removes_the_attractive_tail():
    e, v = 0.5, 0.1
    dt = contact_time(v) / 500.0

    def attractive_steps(model):
        sim, rec = head_on(e, v, dt, model=model, record=True)
        run_through_contact(sim, contact_time(v))
        f = np.array(rec.f)[:, 0]
        x = np.array(rec.x)[:, 0]
        in_contact = np.abs(x) < RADIUS      # sphere 2 mirrors sphere 1: distance = 2|x1| < 2r
        assert np.count_nonzero(in_contact) > 100
        # sphere 1 sits at −x: a force toward sphere 2 (attraction) is f_x > 0
        return f, in_contact, np.count_nonzero(in_contact & (f > 0.0))

    # spec §5: without limitForce a damped Hertz contact ends slightly attractive
    # (k_n δ − γ_n v_n < 0 once δ is small and the spheres separate)
    f, contact, n_attract = attractive_steps(MODEL)
    assert n_attract > 0
    assert np.all(f[~contact] == 0.0)
    f_on, _, n_on = attractive_steps(MODEL + " limitForce on")
    assert n_on == 0
    assert np.all(f_on <= 0.0)
