"""``cohesion bond`` (contact-models.md §7): the parallel bond against the beam formulas, its
breakage, a bonded cantilever against Euler–Bernoulli, and ``disableNormalWhenBonded``.

The two-particle tests prescribe the motion (no integrator: positions, velocities and spins stay
as set, or ``fix move linear`` moves one sphere at constant velocity), so the bond's displacement
is known exactly and the loads can be compared with the formulas

    F_n = k_n A ΔL,   F_t = k_t A s,   T_n = k_t J Δθ_n,   T_t = k_n I Δθ_t,
    r_b = λ min(r_i, r_j),  A = π r_b²,  I = π r_b⁴/4,  J = π r_b⁴/2.

The spheres sit 10 µm apart, so only the bond acts (no contact force).
"""
import math

import numpy as np
import pytest

import jkrdem
from helpers import GAMMA, W, JKRTheory, e_star, make_sim, place_pair, set_gap
from jkrdem.contact.history import BOND
from jkrdem.integrate.fixes import MoveLinear

R = 1e-3                 # sphere radius
GAP = 1e-5               # surface gap: the bond alone acts
L0 = 2 * R + GAP         # bond length at creation
LAMBDA = 0.8
RB = LAMBDA * R
AREA = math.pi * RB ** 2
INERTIA = math.pi * RB ** 4 / 4
POLAR = math.pi * RB ** 4 / 2
KN, KT = 1e10, 4e9
DT = 1e-7

BOND_PROPS = {"radiusMultiplierBond": LAMBDA, "normalBondStiffnessPerUnitArea": KN,
              "tangentialBondStiffnessPerUnitArea": KT, "createDistanceBond": 2.5e-3,
              "maxDistanceBond": 3e-3, "maxSigmaBond": 1e30, "maxTauBond": 1e30}


def bond_sim(settings: str = "dampingBond off", normal: str = "hertz", gap: float = GAP,
             props: dict | None = None, mu: float = 0.5):
    """Two 1 mm spheres (id 1 at the origin, id 2 on +x) and the bond model; the bond forms in
    step 1 (tsCreateBond 1)."""
    model = f"model {normal} tangential history cohesion bond {settings}"
    sim = make_sim(model, e=1.0, mu=mu, gamma=GAMMA if normal.startswith("jkr") else None)
    sim.set_property("tsCreateBond", "scalar", [1])
    for name, value in {**BOND_PROPS, **(props or {})}.items():
        sim.set_property(name, "peratomtypepair", [[value]])
    place_pair(sim, R, R, gap)
    sim.dt = DT
    return sim


def bonded(sim) -> bool:
    nl = sim.neighbor
    return bool(nl.n_pairs and nl.hist[0, BOND] != 0.0)


def move(sim, velocity, ids=(2,)):
    sim.define_group("moved", sim.state.index_of(list(ids)))
    sim.add_fix(MoveLinear("move", velocity, "moved"))


def loads(sim):
    f = sim.extract("f")
    t = sim.extract("torque")
    return f[0], f[1], t[0], t[1]


def test_bond_forms_with_zero_load_at_ts_create_bond():
    sim = bond_sim()
    sim.run(0)
    assert not bonded(sim)
    sim.run(1)                       # step 1 = tsCreateBond
    assert bonded(sim)
    assert sim.neighbor.hist[0, BOND + 1] == pytest.approx(L0, rel=1e-15)   # L_0
    assert np.all(sim.extract("f") == 0.0) and np.all(sim.extract("torque") == 0.0)


@pytest.mark.parametrize("u", [2e-2, -2e-2])
def test_tension_and_compression_follow_the_normal_beam_law(u):
    """F_n = k_n A (L − L_0) pulls (pushes) the spheres together (apart); measured at four
    stretches. 1e-6 relative: the law is explicit in the positions, so only round-off
    (~1e-13 here) separates code and formula."""
    sim = bond_sim()
    sim.run(1)
    move(sim, (u, 0.0, 0.0))
    for n in (100, 200, 300, 400):
        sim.run(100)
        x = sim.extract("x")
        stretch = x[1, 0] - x[0, 0] - L0
        assert stretch == pytest.approx(n * u * DT, rel=1e-9)
        f1, f2, t1, t2 = loads(sim)
        assert f1[0] == pytest.approx(KN * AREA * stretch, rel=1e-6)
        assert np.all(f2 == -f1) and abs(f1[1]) + abs(f1[2]) == 0.0
        assert np.all(t1 == 0.0) and np.all(t2 == 0.0)


def test_shear_force_and_its_moments():
    """Sphere 2 moves sideways by s: F_t = k_t A s on sphere 1, towards sphere 2's motion, and
    each sphere feels the moment (L/2)·F_t of the shear force about its centre (the bond centre
    halves L for equal radii); force and moments balance. 1e-6 relative: the pair turns by
    s/L ≤ 5e-4, and the spec's rotation of the stored force with the pair (projection) differs
    from a rigid rotation by ~(s/L)²/6 ≈ 4e-8."""
    sim = bond_sim()
    sim.run(1)
    u = 1e-2
    move(sim, (0.0, u, 0.0))
    for n in (250, 500, 1000):
        sim.run(n - (sim.step - 1))
        x = sim.extract("x")
        d = x[0] - x[1]
        L = np.linalg.norm(d)
        nrm = d / L
        s = n * u * DT
        f1, _, t1, t2 = loads(sim)
        ft = f1 - np.dot(f1, nrm) * nrm
        assert np.linalg.norm(ft) == pytest.approx(KT * AREA * s, rel=1e-6)
        assert ft[1] > 0.0
        # the explicit normal force of the stretch L − L_0 ≈ s²/(2 L_0)
        assert -np.dot(f1, nrm) == pytest.approx(KN * AREA * (L - L0), rel=1e-6)
        assert t1[2] == pytest.approx(0.5 * L * np.linalg.norm(ft), rel=1e-6)
        assert t2[2] == pytest.approx(t1[2], rel=1e-12)
        moment = t1 + t2 + np.cross(d, f1)      # about sphere 2's centre
        assert np.max(np.abs(moment)) < 1e-12 * L * np.linalg.norm(f1)


def test_twisting_moment_follows_the_torsion_law():
    """Sphere 1 spins about the bond axis: T_n = −k_t J Δθ on it, +k_t J Δθ on sphere 2, and no
    force (the spin moves no point of the bond sideways). Exact up to round-off (1e-12)."""
    sim = bond_sim()
    sim.run(1)
    w = 3.0
    sim.state.omega[sim.state.index_of([1])[0]] = (w, 0.0, 0.0)
    for n in (200, 400, 600):
        sim.run(200)
        f1, _, t1, t2 = loads(sim)
        expected = -KT * POLAR * w * n * DT
        assert t1[0] == pytest.approx(expected, rel=1e-12)
        assert t2[0] == pytest.approx(-expected, rel=1e-12)
        assert np.all(f1 == 0.0)


def test_bending_moment_follows_the_beam_law():
    """Spheres turned in opposite senses about z (ω_1 = −ω_2, so the bond centre does not
    slide): T_t = −k_n I (θ_1 − θ_2) on sphere 1, the opposite on sphere 2, no shear force.
    Exact up to round-off (1e-12)."""
    sim = bond_sim()
    sim.run(1)
    w = 2.0
    rows = sim.state.index_of([1, 2])
    sim.state.omega[rows[0]] = (0.0, 0.0, w)
    sim.state.omega[rows[1]] = (0.0, 0.0, -w)
    for n in (150, 300):
        sim.run(150)
        f1, _, t1, t2 = loads(sim)
        expected = -KN * INERTIA * 2 * w * n * DT
        assert t1[2] == pytest.approx(expected, rel=1e-12)
        assert t2[2] == pytest.approx(-expected, rel=1e-12)
        assert np.max(np.abs(f1)) < 1e-12 * abs(expected) / R


# displacement that breaks the bond (x*), and the motion that applies it
SIGMA, TAU = 2.05373e5, 1.5013e5        # chosen so no break falls on a step boundary
BREAKS = {
    # σ = |F_n|/A = k_n ΔL
    "tension": (SIGMA / KN, "move", (1e-2, 0.0, 0.0), 1e-2 * DT),
    # τ = |F_t|/A = k_t s; both spheres spin alike (no bending, the pair does not turn, so
    # s = L_0 ω t exactly; a translation would turn the pair by s/L ≈ 2 % before it breaks)
    "shear": (TAU / KT, "spin", ((0, 0, 50.0), (0, 0, 50.0)), L0 * 50.0 * DT),
    # τ = |T_n| r_b/J = k_t r_b Δθ
    "twist": (TAU / (KT * RB), "spin", ((70.0, 0, 0), (0, 0, 0)), 70.0 * DT),
    # σ = |T_t| r_b/I = k_n r_b Δθ
    "bend": (SIGMA / (KN * RB), "spin", ((0, 0, 50.0), (0, 0, -50.0)), 100.0 * DT),
}


@pytest.mark.parametrize("mode", list(BREAKS))
def test_breaks_at_the_stated_stress_within_one_step(mode):
    """stressBreak on: the bond must hold through the last step at which σ ≤ maxSigmaBond and
    τ ≤ maxTauBond, and be gone one step later (the break is tested on this step's loads, so it
    comes within one step's displacement increment of the stated stress). Afterwards nothing
    acts (the spheres are apart)."""
    limit, how, motion, per_step = BREAKS[mode]
    sim = bond_sim("stressBreak on dampingBond off",
                   props={"maxSigmaBond": SIGMA, "maxTauBond": TAU})
    sim.run(1)
    if how == "move":
        move(sim, motion)
    else:
        rows = sim.state.index_of([1, 2])
        sim.state.omega[rows[0]] = motion[0]
        sim.state.omega[rows[1]] = motion[1]
    steps = math.floor(limit / per_step)       # last step at or below the limit
    assert limit / per_step - steps > 0.05     # clear of a tie, for a sharp test
    sim.run(steps)
    assert bonded(sim), f"{mode}: broke before the stated stress"
    sim.run(1)
    assert not bonded(sim), f"{mode}: still bonded one step past the stated stress"
    assert np.all(sim.extract("f") == 0.0) and np.all(sim.extract("torque") == 0.0)
    sim.run(10)
    assert not bonded(sim)                     # never heals


def test_breaks_beyond_max_distance_bond():
    """stressBreak off: the bond breaks at the first step with L > maxDistanceBond."""
    dmax = L0 + 3.3e-7
    sim = bond_sim(props={"maxDistanceBond": dmax})
    sim.run(1)
    move(sim, (1e-2, 0.0, 0.0))
    sim.run(math.floor((dmax - L0) / (1e-2 * DT)))
    assert bonded(sim)
    sim.run(1)
    assert not bonded(sim)


def test_bond_damping_reduces_each_load_against_the_motion():
    """dampingBond on: F_damped = F − α|F| sign(v) per component; pulling apart (sphere 2 moves
    +x, so sphere 1's relative normal velocity points −x while its tension force points +x),
    the tension on sphere 1 is (1 + α)·k_n A ΔL. The stored load stays undamped: stop the
    motion and it is k_n A ΔL again."""
    alpha = 0.3
    props = {p: alpha for p in ("dampingNormalForceBond", "dampingTangentialForceBond",
                                "dampingNormalTorqueBond", "dampingTangentialTorqueBond")}
    sim = bond_sim("dampingBond on", props=props)
    sim.run(1)
    move(sim, (1e-2, 0.0, 0.0))
    sim.run(200)
    x = sim.extract("x")
    stretch = x[1, 0] - x[0, 0] - L0
    assert sim.extract("f")[0, 0] == pytest.approx((1 + alpha) * KN * AREA * stretch, rel=1e-12)
    sim.unfix("move")
    sim.state.v[:] = 0.0
    sim.run(1)
    assert sim.extract("f")[0, 0] == pytest.approx(KN * AREA * stretch, rel=1e-12)


def test_bond_survives_rebuilds_reorders_and_restarts(tmp_path):
    """The bond state lives in the per-contact history: a neighbour rebuild (forced by a
    permutation of the particle rows) and a restart keep it and its loads."""
    sim = bond_sim()
    sim.run(1)
    sim.state.omega[sim.state.index_of([1])[0]] = (3.0, 0.0, 0.0)
    sim.run(100)
    before = sim.extract("torque").copy()
    sim.state.permute(np.array([1, 0]))     # rows swapped: the list stores (2, 1) now
    sim.run(0)
    assert bonded(sim)
    assert np.allclose(sim.extract("torque"), before, rtol=1e-12, atol=0.0)
    path = tmp_path / "bond.h5"
    sim.command(f"write_restart {path}")
    again = jkrdem.Simulation(quiet=True)
    again.command(f"read_restart {path}")
    again.run(0)
    assert bonded(again)
    assert np.allclose(again.extract("torque"), before, rtol=1e-12, atol=0.0)


def test_pair_gran_local_shows_the_bond_state():
    sim = bond_sim()
    sim.run(1)
    from jkrdem.compute.pair_local import PairGranLocal
    c = PairGranLocal("c", "all", ["id", "delta", "neck", "bond"])
    rows = c.compute_local(sim)
    assert rows.shape == (1, 6)
    assert rows[0, 2] == 0 and rows[0, 3] == pytest.approx(-GAP)   # no periodic image, apart
    assert rows[0, 4] == 0 and rows[0, 5] == 1                     # not a JKR neck; bonded


# -- cantilever --------------------------------------------------------------------------------
def test_bonded_chain_cantilever_deflects_as_euler_bernoulli():
    """n = 11 touching spheres (r = 1 mm) along x, bonded to their neighbours, sphere 1 clamped
    (fix move linear 0 0 0: no motion, no spin), gravity −z on the others: a cantilever of
    length L = (n − 1)·2r under its own weight.

    Beam stiffness from the bond: a bond of length ℓ = 2r resists a relative rotation Δθ with
    M = k_n I Δθ, the curvature of a beam segment of length ℓ with EI = k_n I ℓ.
    Load: w = m g/ℓ. The tip sphere is given half the density, so each sphere carries the load
    of the beam length it stands for (trapezoidal lumping); with it the discrete chain — hinges
    at the bond centres (k − ½)ℓ, moments from the nodal weights — gives exactly
    Σ_u (u² − u + ½)(u − ½)/2 = 1250 = n_b⁴/8 for n_b = 10 bonds, i.e. δ = wL⁴/(8EI): so
    Euler–Bernoulli is the reference itself, not only its limit. The bonds' shear compliance adds
    Σ_k V_k/(k_t A) = 50 m g/(k_t A) = 0.25 % (k_t = k_n); the tilt of ~1e-3 rad is
    geometrically linear. Contact and friction are off while bonded (disableNormalWhenBonded,
    disableTangentialWhenBonded): the bonds alone carry the load.

    The beam is brought to rest by kinetic damping (dynamic relaxation: all velocities are
    zeroed whenever the kinetic energy has passed a maximum), not by the bond damping, whose
    α|F|·sign(v) switches with the fast shear vibrations and hardly damps the slow bending mode.

    Tolerance 5 % against Euler–Bernoulli (the acceptance criterion); and 0.1 % against
    Euler–Bernoulli plus the shear compliance (what is left: the relaxation's convergence).
    Measured: tip / (wL⁴/8EI) = 1.0025."""
    n, r, rho, g = 11, 1e-3, 2500.0, 9.81
    kn = 3e10
    model = ("model hertz tangential history cohesion bond settings disableNormalWhenBonded on "
             "disableTangentialWhenBonded on dampingBond off")
    sim = make_sim(model, e=0.5, gamma=None, lo=(-0.01, -0.01, -0.03), hi=(0.03, 0.01, 0.01),
                   skin=2e-4)
    sim.set_property("tsCreateBond", "scalar", [1])
    props = {"radiusMultiplierBond": 1.0, "normalBondStiffnessPerUnitArea": kn,
             "tangentialBondStiffnessPerUnitArea": kn, "createDistanceBond": 2.2 * r,
             "maxDistanceBond": 3 * r}
    for name, value in props.items():
        sim.set_property(name, "peratomtypepair", [[value]])
    x = np.zeros((n, 3))
    x[:, 0] = 2 * r * np.arange(n)
    sim.add_particles(x, radius=r, density=rho)
    tip_row = sim.state.index_of([n])
    sim.state.density[tip_row] = 0.5 * rho
    sim.state.update_mass(tip_row)
    sim.define_group("clamp", sim.state.index_of([1]))
    sim.define_group("free", sim.state.index_of(list(range(2, n + 1))))
    sim.add_fix(MoveLinear("clamp", (0.0, 0.0, 0.0), "clamp"))
    sim.add_fix(jkrdem.NVESphere("nve", "free"))
    sim.dt = 2e-6
    sim.run(1)                                  # bonds form at rest, before gravity acts
    assert int((sim.neighbor.hist[:, BOND] != 0).sum()) == n - 1
    sim.add_fix(jkrdem.Gravity("g", g, (0, 0, -1), "free"))

    s = sim.state
    def kinetic():
        return float(np.sum(s.mass * (0.5 * np.sum(s.v ** 2, 1)
                                      + 0.2 * s.radius ** 2 * np.sum(s.omega ** 2, 1))))

    last, tips = 0.0, []
    for _ in range(800):
        sim.run(50)
        e = kinetic()
        if e < last:
            s.v[:] = 0.0
            s.omega[:] = 0.0
            e = 0.0
        last = e
        tips.append(-sim.extract("x")[n - 1, 2])
        if len(tips) > 40 and abs(tips[-1] - tips[-40]) < 1e-5 * tips[-1]:
            break
    tip = tips[-1]
    ell = 2 * r
    m = rho * 4 / 3 * math.pi * r ** 3
    EI = kn * (math.pi * r ** 4 / 4) * ell
    L = (n - 1) * ell
    w = m * g / ell
    euler_bernoulli = w * L ** 4 / (8 * EI)
    shear = 50 * m * g / (kn * math.pi * r ** 2)
    assert tip == pytest.approx(euler_bernoulli, rel=0.05)
    assert tip == pytest.approx(euler_bernoulli + shear, rel=1e-3)
    assert int((sim.neighbor.hist[:, BOND] != 0).sum()) == n - 1


# -- disableNormalWhenBonded -----------------------------------------------------------------
JKR_PROPS = {"createDistanceBond": 2.5e-3, "maxDistanceBond": 2.01e-3}


def jkr_force(delta: float) -> float:
    th = JKRTheory(W, e_star(), R / 2)
    return float(th.force(th.a_hat_of_delta(delta)))


def normal_force(sim) -> float:
    return -float(sim.extract("f")[0, 0])        # positive = repulsive


def test_disable_normal_when_bonded_on_leaves_only_the_bond():
    """Spheres overlapping by δ_0 = 2.2 δ_c bond in step 1: no force at all then (JKR alone would
    push with 1.2 F_c); pressed further by Δ, the force is the bond's k_n A Δ alone, not
    F_JKR(δ_0 + Δ) + k_n A Δ. 1e-10 relative: L_0 − L = Δ = 10 nm is a difference of two
    2 mm distances, good to ε·L/Δ ≈ 2e-11 (measured 4e-11)."""
    d0, dd = 2e-6, 1e-8
    sim = bond_sim("disableNormalWhenBonded on dampingBond off", normal="jkr", gap=-d0,
                   props=JKR_PROPS)
    sim.run(1)
    assert bonded(sim) and np.all(sim.extract("f") == 0.0)
    set_gap(sim, R, R, -(d0 + dd))
    sim.run(1)
    assert normal_force(sim) == pytest.approx(KN * AREA * dd, rel=1e-10)
    assert abs(jkr_force(d0 + dd)) > 0.5 * KN * AREA * dd      # the JKR force would show


def test_disable_normal_when_bonded_after_break_and_separation_jkr_returns():
    """The bond breaks (twisted beyond maxTauBond) while the spheres overlap: the normal force
    stays off (the pair does not spring apart on the overlap the bond held). Pulled apart beyond
    the JKR range and pressed together again, they feel the JKR force F_JKR(δ) of the theory
    (1e-8 relative: the engine's contact radius is a Newton solve to ~1e-10), and no bond forms
    again (tsCreateBond has passed)."""
    d0 = 2e-6
    sim = bond_sim("disableNormalWhenBonded on stressBreak on dampingBond off", normal="jkr",
                   gap=-d0, props={**JKR_PROPS, "maxSigmaBond": 1e30, "maxTauBond": TAU})
    sim.run(1)
    sim.state.omega[sim.state.index_of([1])[0]] = (70.0, 0.0, 0.0)
    sim.run(math.floor(TAU / (KT * RB) / (70.0 * DT)) + 1)
    assert not bonded(sim)
    sim.state.omega[:] = 0.0
    sim.run(5)
    assert np.all(sim.extract("f") == 0.0)          # still touching: normal force still off
    set_gap(sim, R, R, 1e-6)                         # apart: the contact ends
    sim.run(1)
    assert np.all(sim.extract("f") == 0.0)
    for delta in (1e-6, 3e-6):
        set_gap(sim, R, R, -delta)
        sim.run(1)
        assert normal_force(sim) == pytest.approx(jkr_force(delta), rel=1e-8)
    assert not bonded(sim)


def test_disable_normal_when_bonded_off_both_act():
    """Default off: the overlapping bonded pair feels F_JKR(δ) plus the bond's k_n A Δ
    (1e-8 relative, the JKR contact radius; measured 2e-11)."""
    d0, dd = 2e-6, 1e-8
    sim = bond_sim("dampingBond off", normal="jkr", gap=-d0, props=JKR_PROPS)
    sim.run(1)
    assert bonded(sim)
    assert normal_force(sim) == pytest.approx(jkr_force(d0), rel=1e-8)   # the bond carries 0
    set_gap(sim, R, R, -(d0 + dd))
    sim.run(1)
    assert normal_force(sim) == pytest.approx(jkr_force(d0 + dd) + KN * AREA * dd, rel=1e-8)



@pytest.mark.parametrize("disable", ["off", "on"])
def test_disable_tangential_when_bonded(disable):
    """Bonded spheres overlapping by δ, sphere 2 sliding sideways (positions held, no
    integrator), the bond carrying no shear (shearStress off) and the normal force off while
    bonded. disableTangentialWhenBonded off: friction still acts, at the Coulomb limit μ k_n δ
    of the normal force the normal model computed (LIGGGHTS-INL hands it over even when it is
    not applied); on: no tangential force at all. 1e-10 relative."""
    mu, delta = 0.4, 1e-6
    sim = bond_sim(f"disableNormalWhenBonded on disableTangentialWhenBonded {disable} "
                   "shearStress off dampingBond off", gap=-delta, mu=mu)
    sim.run(1)
    assert bonded(sim)
    sim.state.v[sim.state.index_of([2])[0]] = (0.0, 0.1, 0.0)
    sim.run(300)
    ft = sim.extract("f")[0, 1]
    if disable == "on":
        assert ft == 0.0
    else:
        kn_delta = 4 / 3 * e_star() * math.sqrt(R / 2 * delta) * delta
        assert ft == pytest.approx(mu * kn_delta, rel=1e-10)
    assert sim.extract("f")[0, 0] == 0.0           # no normal force: the bond holds L_0

@pytest.mark.parametrize("text", [
    "model hertz cohesion bond",
    ("model jkr/general tangential no_history cohesion bond rolling_friction epsd2 settings "
     "disableNormalWhenBonded on disableTangentialWhenBonded on stressBreak on "
     "createBondAlways on dampingBond off tensionStress off shearTorqueStress off"),
    "model hertz cohesion sjkr2 tangential_reduce on",
    "model hooke rolling_friction cdt limitForce on"])
def test_model_with_bond_cohesion_and_rolling_round_trips(text):
    """describe() spells out every setting and parse_model reads it back (restarts and the
    resume fingerprint rely on it)."""
    from jkrdem.contact.model import parse_model
    m = parse_model(text)
    assert parse_model(m.describe()) == m


def test_bond_keywords_and_disable_flags_need_the_bond_model():
    from jkrdem.contact.model import ContactModel, parse_model
    for text, token in [("model hertz dampingBond off", "dampingBond"),
                        ("model jkr cohesion sjkr2 stressBreak on", "cohesion"),
                        ("model hertz disableTangentialWhenBonded on",
                         "disableTangentialWhenBonded")]:
        with pytest.raises(jkrdem.InputError) as err:
            parse_model(text)
        assert token in str(err.value)
    with pytest.raises(jkrdem.InputError, match="setting of cohesion bond"):
        ContactModel("hertz", stress_break=True)
    m = parse_model("model hertz cohesion bond disableNormalWhenBonded on")
    assert m.disable_normal_when_bonded and m.cohesion == "bond"
    needed = [p for p, _ in m.required_properties()]
    assert {"maxDistanceBond", "tsCreateBond", "dampingNormalForceBond"} <= set(needed)
    assert "maxSigmaBond" not in needed
