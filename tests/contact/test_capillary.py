"""``cohesion easo/capillary/viscous`` against its closed forms (docs/physics.md §7).

The formulas are written out independently of the engine, from the spec: the bridge volume,
rupture distance and capillary force in jkrdem.tools.validate.theory (which ``jkrdem
validate`` uses too), the viscous forces here. Tolerances: the static forces are one evaluation of the same
closed form in another order of operations, so 1e-10 relative is rounding with a margin of
10⁴; the energy balance is a time integral of a trajectory sampled every step (trapezoid rule,
error O(Δt²) of a force that changes by ~10 % over the run: below 1e-4), held to the 1 % the
issue asks; the closed-form speed change of a purely viscous separation is a continuous-time
result, which velocity Verlet meets only to first order in Δt with a force that depends on the
velocity (the half-step velocity enters it): 1 % of the change allowed.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import jkrdem
from helpers import E, NU, RHO, make_sim, normal_force_on_1, place_pair, set_gap
from jkrdem.contact.cohesion import easo_capillary_viscous as cap
from jkrdem.tools.validate import theory
from jkrdem.walls import CylinderWall, PlaneWall

MODEL = "model hertz tangential history cohesion easo/capillary/viscous"
R1, R2 = 1.0e-3, 1.5e-3
SIGMA, ETA, PHI, THETA_DEG, M_RATIO = 0.072, 1.0e-3, 0.01, 30.0, 0.01


def wet(sim, *, sigma=SIGMA, eta=ETA, phi=PHI, angles=(THETA_DEG,), m=M_RATIO, reach=1.1):
    sim.set_property("surfaceLiquidContentInitial", "scalar", phi)
    sim.set_property("surfaceTension", "scalar", sigma)
    sim.set_property("fluidViscosity", "scalar", eta)
    sim.set_property("contactAngle", "peratomtype", list(angles))
    sim.set_property("minSeparationDistanceRatio", "scalar", m)
    sim.set_property("maxSeparationDistanceRatio", "scalar", reach)
    return sim


def wet_sim(**kw):
    return wet(make_sim(MODEL, e=0.9, gamma=None), **kw)


# -- the closed forms, from the spec -----------------------------------------------------------

def bridge(ri, rj, phi=PHI, theta=math.radians(THETA_DEG)):
    """(V, s_rupt) of a pair (rj = 0: a wall)."""
    v = theory.bridge_volume(ri, rj, phi)
    return v, theory.rupture_distance(v, theta)


def f_cap(s, ri, rj, phi=PHI, theta=math.radians(THETA_DEG), sigma=SIGMA):
    return theory.capillary_force(s, ri, rj, phi, theta, sigma)


def viscous(s, r_star, vn, vt, eta=ETA, m=M_RATIO):
    """(F_n, F_t) of the bridge's viscosity; v_n > 0 separating."""
    gap = max(m, s / r_star)
    return (-6 * math.pi * eta * r_star * vn / gap,
            -6 * math.pi * eta * r_star * (8 / 15 * math.log(1 / gap) + 0.9588) * vt)


def hertz(delta, r_star):
    es = 1.0 / (2 * (1 - NU ** 2) / E)
    return 4.0 / 3.0 * es * math.sqrt(r_star * delta) * delta


def formed(sim, ri=R1, rj=R2):
    """Place the pair overlapping by 1 µm and run one step (no integrator: nothing moves; a
    step, unlike run 0, updates the contact history): the bridge forms."""
    place_pair(sim, ri, rj, gap=-1e-6)
    sim.run(1)
    return sim


def bridge_flags(sim):
    return sim.neighbor.hist[: sim.neighbor.n_pairs, cap.BRIDGE]


# -- pairs -------------------------------------------------------------------------------------

def test_in_contact_force_is_hertz_plus_capillary_at_zero_gap():
    sim = formed(wet_sim(eta=0.0))
    r_star = R1 * R2 / (R1 + R2)
    expected = hertz(1e-6, r_star) + f_cap(0.0, R1, R2)
    assert normal_force_on_1(sim) == pytest.approx(expected, rel=1e-10, abs=0.0)
    assert bridge_flags(sim).max() == 1.0


@pytest.mark.parametrize("frac", [0.0, 0.5, 0.99])
def test_capillary_force_while_apart_equals_the_formula(frac):
    sim = formed(wet_sim())
    _, s_rupt = bridge(R1, R2)
    set_gap(sim, R1, R2, frac * s_rupt)
    sim.run(1)
    assert normal_force_on_1(sim) == pytest.approx(f_cap(frac * s_rupt, R1, R2), rel=1e-10,
                                                   abs=0.0)
    f = sim.extract("f")
    assert np.all(f[:, 1:] == 0.0) and f[0, 0] == -f[1, 0]


def test_no_liquid_is_dry():
    """Liquid content 0: no bridge, the force is the Hertz force alone, in contact and apart."""
    sim = formed(wet_sim(phi=0.0, eta=0.0))
    assert normal_force_on_1(sim) == pytest.approx(hertz(1e-6, R1 * R2 / (R1 + R2)), rel=1e-12)
    set_gap(sim, R1, R2, 1e-6)
    sim.run(1)
    assert normal_force_on_1(sim) == 0.0


def test_no_force_before_first_contact():
    """Within s_rupt but never touched: no bridge, no force (it forms only at contact)."""
    sim = wet_sim()
    _, s_rupt = bridge(R1, R2)
    place_pair(sim, R1, R2, gap=0.5 * s_rupt)
    sim.run(1)
    assert normal_force_on_1(sim) == 0.0


def test_bridge_ruptures_within_one_step_and_reforms_only_at_contact():
    sim = formed(wet_sim())
    _, s_rupt = bridge(R1, R2)
    set_gap(sim, R1, R2, 0.99 * s_rupt)
    sim.run(1)
    assert normal_force_on_1(sim) < 0.0
    set_gap(sim, R1, R2, 1.01 * s_rupt)       # the step it passes s_rupt: gone
    sim.run(1)
    assert normal_force_on_1(sim) == 0.0
    assert bridge_flags(sim).max() == 0.0
    set_gap(sim, R1, R2, 0.5 * s_rupt)        # back within reach: still nothing
    sim.run(1)
    assert normal_force_on_1(sim) == 0.0
    set_gap(sim, R1, R2, -1e-6)               # touched again: a new bridge
    sim.run(1)
    set_gap(sim, R1, R2, 0.5 * s_rupt)
    sim.run(1)
    assert normal_force_on_1(sim) == pytest.approx(f_cap(0.5 * s_rupt, R1, R2), rel=1e-10)


def test_bridge_survives_a_neighbour_rebuild():
    """The bridge column is the first of the cohesion block: the list carries the row over a
    rebuild while it is set, also after the contact block was cleared."""
    sim = formed(wet_sim())
    _, s_rupt = bridge(R1, R2)
    builds = sim.neighbor.builds
    set_gap(sim, R1, R2, 0.9 * s_rupt)        # a move far beyond half the skin: rebuilt
    sim.run(1)
    assert sim.neighbor.builds > builds
    assert normal_force_on_1(sim) == pytest.approx(f_cap(0.9 * s_rupt, R1, R2), rel=1e-10)


def test_pair_contact_angle_is_the_mean_of_the_types():
    sim = two_type_sim(angles=(10.0, 50.0))
    sim.set_pair_model(MODEL)
    sim.add_particles([[0.0, 0.0, 0.0], [R1 + R2 - 1e-6, 0.0, 0.0]], radius=[R1, R2],
                      density=RHO, type=[1, 2])
    sim.run(1)
    theta = math.radians(30.0)
    _, s_rupt = bridge(R1, R2, theta=theta)
    set_gap(sim, R1, R2, 0.5 * s_rupt)
    sim.run(1)
    assert normal_force_on_1(sim) == pytest.approx(f_cap(0.5 * s_rupt, R1, R2, theta=theta),
                                                   rel=1e-10)


@pytest.mark.parametrize("frac", [0.001, 0.5])     # s/R* below and above minSeparationDistanceRatio
def test_viscous_forces_equal_the_formula(frac):
    sim = formed(wet_sim())
    _, s_rupt = bridge(R1, R2)
    s = frac * s_rupt
    set_gap(sim, R1, R2, s)
    vn, vt = 0.02, 0.01            # particle 2 moves away along +x and along +y
    sim.state.v[sim.state.index_of([2])[0]] = (vn, vt, 0.0)
    sim.run(1)
    r_star = R1 * R2 / (R1 + R2)
    # on particle 1, n points from 2 to 1 (−x): v_n = (v1 − v2)·n = +vn, v_t = −vt ŷ
    fn_visc, ft_visc = viscous(s, r_star, vn, -vt)
    f = sim.extract("f")[0]
    assert -f[0] == pytest.approx(f_cap(s, R1, R2) + fn_visc, rel=1e-10)
    assert f[1] == pytest.approx(ft_visc, rel=1e-10)
    t = sim.extract("torque")
    lever_1 = R1 + 0.5 * s
    assert t[0, 2] == pytest.approx(lever_1 * ft_visc, rel=1e-10)   # −ℓ n × F_t, n = −x̂


def test_viscous_energy_dissipated_equals_the_work_of_its_force():
    """No surface tension: the only force while apart is the viscous one. The kinetic energy
    lost over the run equals ∫ F_n v_n dt (1 %), and the separation speed follows the closed
    form m* dv/ds = −6π η R*²/s (s/R* above m): v(s) = v0 − 6π η R*² ln(s/s0)/m*."""
    eta = 0.1          # a viscous oil: the speed drops by a fifth within the bridge
    sim = formed(wet_sim(sigma=0.0, eta=eta))
    _, s_rupt = bridge(R1, R2)
    r_star = R1 * R2 / (R1 + R2)
    s0 = 0.05 * s_rupt
    assert s0 / r_star > M_RATIO
    set_gap(sim, R1, R2, s0)
    m1, m2 = (4 / 3 * math.pi * r ** 3 * RHO for r in (R1, R2))
    m_star = m1 * m2 / (m1 + m2)
    v0 = 0.05
    rows = sim.state.index_of([1, 2])
    sim.state.v[rows[0]] = (-v0 * m2 / (m1 + m2), 0, 0)
    sim.state.v[rows[1]] = (v0 * m1 / (m1 + m2), 0, 0)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 2e-7
    ke0 = 0.5 * m_star * v0 ** 2
    work, prev = 0.0, None
    for _ in range(400):
        x, v = sim.extract("x"), sim.extract("v")
        s, vrel = x[1, 0] - x[0, 0] - R1 - R2, v[1, 0] - v[0, 0]
        power = viscous(s, r_star, vrel, 0.0, eta=eta)[0] * vrel
        if prev is not None:
            work += 0.5 * (power + prev) * sim.dt
        prev = power
        sim.run(1)
    x, v = sim.extract("x"), sim.extract("v")
    s, vrel = x[1, 0] - x[0, 0] - R1 - R2, v[1, 0] - v[0, 0]
    work += 0.5 * (viscous(s, r_star, vrel, 0.0, eta=eta)[0] * vrel + prev) * sim.dt
    ke = 0.5 * m1 * v[0, 0] ** 2 + 0.5 * m2 * v[1, 0] ** 2
    assert s < s_rupt and bridge_flags(sim).max() == 1.0          # the bridge held throughout
    assert ke0 - ke > 0.05 * ke0                                    # a real loss, not noise
    assert ke0 - ke == pytest.approx(-work, rel=1e-2)
    dv_theory = 6 * math.pi * eta * r_star ** 2 * math.log(s / s0) / m_star
    assert v0 - vrel == pytest.approx(dv_theory, rel=1e-2)


# -- walls -------------------------------------------------------------------------------------

def two_type_sim(angles=(THETA_DEG, 50.0), eta=ETA):
    """Two wet types of the same solid with contact angles ``angles``; no pair model yet."""
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.create_box((-0.05,) * 3, (0.05,) * 3, ntypes=2)
    sim.set_property("youngsModulus", "peratomtype", [E, E])
    sim.set_property("poissonsRatio", "peratomtype", [NU, NU])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.9, 0.9], [0.9, 0.9]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5, 0.5], [0.5, 0.5]])
    wet(sim, eta=eta, angles=angles)
    sim.set_neighbor(2e-4)
    return sim


def _wall_sim(angles=(THETA_DEG, 50.0)):
    return two_type_sim(angles, eta=0.0)


def _wall_theta():
    return math.radians(0.5 * (THETA_DEG + 50.0))   # particle type 1 against wall type 2


@pytest.mark.parametrize("frac", [0.0, 0.5, 0.99, 1.01])
def test_plane_and_cylinder_walls_follow_the_sphere_plane_limit(frac):
    """A plane and a cylinder wall (of a large radius: locally a plane to 1e-10 of the gap is
    not claimed, so its expected force uses the same formula, whose s is the exact distance to
    the cylinder): the bridge forms on contact and acts to s_rupt (V = ½ V_i, R₂ = r_i,
    √(r_i r_j) → 2 r_i), and is gone beyond it."""
    sim = _wall_sim()
    sim.add_particles([[0.0, 0.0, R1 - 1e-6], [0.0, 0.04 - R1 + 1e-6, 0.03]], radius=R1,
                      density=RHO)
    sim.add_fix(PlaneWall("floor", MODEL, "zplane", 0.0, material_type=2))
    sim.add_fix(CylinderWall("tube", MODEL, "zcylinder", 0.04, 0.0, 0.0, material_type=2))
    sim.run(1)
    theta = _wall_theta()
    _, s_rupt = bridge(R1, 0.0, theta=theta)
    s = frac * s_rupt
    sim.state.x[0] = (0.0, 0.0, R1 + s)
    sim.state.x[1] = (0.0, 0.04 - R1 - s, 0.03)
    sim.run(1)
    want = -f_cap(s, R1, 0.0, theta=theta) if frac < 1.0 else 0.0   # towards the wall
    f = sim.extract("f")
    assert f[0, 2] == pytest.approx(-want, rel=1e-10, abs=0.0)
    assert f[1, 1] == pytest.approx(want, rel=1e-10, abs=0.0)


@pytest.mark.parametrize("frac", [0.5, 1.01])
def test_mesh_wall_bridge(frac):
    from jkrdem.walls import shapes
    from jkrdem.walls.mesh import MeshSurface, TriangleMesh
    from jkrdem.walls.mesh_wall import MeshWall
    sim = _wall_sim()
    tris = shapes.rectangle((-0.01, -0.01, 0.0), (0.02, 0, 0), (0, 0.02, 0), 2, 2)
    sim.add_fix(MeshSurface("m", TriangleMesh(tris, 2)))
    sim.add_fix(MeshWall("w", MODEL, ["m"]))
    sim.add_particles([[0.001, 0.002, R1 - 1e-6]], radius=R1, density=RHO)
    sim.run(1)
    theta = _wall_theta()
    _, s_rupt = bridge(R1, 0.0, theta=theta)
    s = frac * s_rupt
    sim.state.x[0] = (0.001, 0.002, R1 + s)
    sim.run(1)
    want = -f_cap(s, R1, 0.0, theta=theta) if frac < 1.0 else 0.0
    assert sim.extract("f")[0, 2] == pytest.approx(-want, rel=1e-10, abs=0.0)


def test_wall_without_first_contact_holds_no_bridge():
    sim = _wall_sim()
    _, s_rupt = bridge(R1, 0.0, theta=_wall_theta())
    sim.add_particles([[0.0, 0.0, R1 + 0.5 * s_rupt]], radius=R1, density=RHO)
    sim.add_fix(PlaneWall("floor", MODEL, "zplane", 0.0, material_type=2))
    sim.run(1)
    assert sim.extract("f")[0, 2] == 0.0


# -- set-up: reach, properties, errors ---------------------------------------------------------

def test_neighbour_reach_holds_the_largest_bridge():
    from jkrdem.contact.table import max_reach
    sim = formed(wet_sim())
    _, s_rupt = bridge(R2, R2)
    assert max_reach(sim.pair.model, sim.pair.coef, R2) == pytest.approx(
        max(s_rupt, 0.1 * 2 * R2), rel=1e-12)
    sim2 = formed(wet_sim(reach=2.0))
    assert max_reach(sim2.pair.model, sim2.pair.coef, R2) == pytest.approx(2 * R2, rel=1e-12)


def test_script_front_end_reads_liggghts_property_names(tmp_path):
    from helpers import hertz_lines
    lines = hertz_lines(e=0.9).replace(
        "pair_style gran model hertz tangential history",
        "pair_style gran model hertz tangential history cohesion easo/capillary/viscous")
    script = tmp_path / "in.wet"
    script.write_text(
        "units si\natom_style granular\nregion box block -0.01 0.01 -0.01 0.01 -0.01 0.01\n"
        "create_box 1 box\n" + lines +
        "fix m5 all property/global surfaceLiquidContentInitial scalar 0.01\n"
        "fix m6 all property/global surfaceTension scalar 0.072\n"
        "fix m7 all property/global fluidViscosity scalar 0.001\n"
        "fix m8 all property/global contactAngle peratomtype 30\n"
        "fix m9 all property/global minSeparationDistanceRatio scalar 0.01\n"
        "fix m10 all property/global maxSeparationDistanceRatio scalar 1.1\n"
        "create_atoms 1 single 0 0 0\ncreate_atoms 1 single 0.0019999 0 0\n"
        "set atom * diameter 0.002 density 2500\ntimestep 1e-7\nrun 1\n")
    sim = jkrdem.Simulation(units="si", quiet=True)
    sim.file(str(script))
    expected = hertz(1e-7, 5e-4) + f_cap(0.0, 1e-3, 1e-3)
    assert normal_force_on_1(sim) == pytest.approx(expected, rel=1e-6)
    assert bridge_flags(sim).max() == 1.0


@pytest.mark.parametrize("name, kind, value, match", [
    ("contactAngle", "peratomtype", [190.0], "contactAngle"),
    ("surfaceLiquidContentInitial", "scalar", -0.01, "surfaceLiquidContentInitial"),
    ("minSeparationDistanceRatio", "scalar", 0.0, "minSeparationDistanceRatio"),
    ("maxSeparationDistanceRatio", "scalar", 0.5, "maxSeparationDistanceRatio"),
])
def test_out_of_range_properties_are_refused(name, kind, value, match):
    sim = wet_sim()
    with pytest.raises(jkrdem.PhysicsError, match=match):
        sim.set_property(name, kind, value)


def test_missing_property_names_the_model():
    sim = make_sim(MODEL, e=0.9, gamma=None)
    sim.set_property("surfaceTension", "scalar", SIGMA)
    place_pair(sim, R1, R2, gap=-1e-6)
    with pytest.raises(jkrdem.InputError, match="easo/capillary/viscous"):
        sim.run(1)


def test_coarse_graining_is_refused():
    sim = wet_sim()
    place_pair(sim, R1, R2, gap=-1e-6)
    with pytest.raises(jkrdem.InputError, match="coarse-graining"):
        sim.set_coarse_graining(2.0)
        sim.run(1)
