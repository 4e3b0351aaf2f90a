"""JKR force versus overlap against the closed-form theory (spec §3, §4).

Tolerance 1e-8·F_c: the engine solves the quartic to ~1e-15 relative; near δ = −δ_c the map
δ → a has an infinite slope (the two branches meet), so a's conditioning there is sqrt(eps) ≈ 1e-8
for *any* method — that point is tested at 1e-7·F_c and says why.
"""
import math

import numpy as np
import pytest

import jkrdem
from helpers import GAMMA, W, JKRTheory, e_star, make_sim, normal_force_on_1, place_pair, set_gap
from jkrdem.contact import coefficients as C
from jkrdem.contact.normal import jkr_general

ES = e_star()

# universal table of spec §4: (a/a0, F/F_c) — δ/δ_c follows from the theory
TABLE = [
    ("zero load", 1.0, 0.0),
    ("zero overlap", (2 / 3) ** (2 / 3), -8 / 9),
    ("maximum tension", 2 ** (-2 / 3), -1.0),
]
TABLE_DELTA = {"zero load": 1.21141, "zero overlap": 0.0, "maximum tension": -0.480750}


def coef_row(model="jkr/general", w=W):
    row = np.zeros(C.NCOEF)
    row[C.E_STAR] = ES
    row[C.W] = w
    row[C.C_JKR] = math.sqrt(2 * math.pi * w / ES)
    row[C.BREAK_RATIO] = 1.0
    return row


def sweep_a_hat(n=400, start=1e-6):
    """â values whose δ/δ_c spans [−1, 100] (denser near the neck). Through the engine δ comes
    from positions (round-off ~1e-16·diameter) and near −δ_c the slope dδ/da vanishes, so engine
    sweeps start at â_min·(1 + 1e-3) (δ/δ_c = −1 + 3e-6), where that round-off costs < 1e-9·F_c."""
    th = JKRTheory(W, ES, 1e-3)
    hi = th.a_hat_of_delta(100 * th.delta_c)
    return np.concatenate([np.geomspace(6 ** (-2 / 3) * (1 + start), 1.0, n // 2),
                           np.linspace(1.0, hi, n // 2)])


@pytest.mark.parametrize("R", [5e-4, 7.5e-4, 1e-3, 3.1e-3])
def test_submodel_matches_theory_across_range(R):
    th = JKRTheory(W, ES, R)
    c = coef_row()
    a_hat = sweep_a_hat()
    deltas = th.delta(a_hat)
    assert deltas.min() < -0.99 * th.delta_c and deltas.max() > 99 * th.delta_c
    for ah, d in zip(a_hat, deltas):
        a = jkr_general.contact_radius(d, R, c, 0.0)
        f, _ = jkr_general.force(d, 0.0, a, R, 1.0, c)
        assert abs(f - th.force(ah)) <= 1e-8 * th.Fc, (d / th.delta_c, f / th.Fc)
        # a warm start from a neighbouring value (as in a run) gives the same force
        a_warm = jkr_general.contact_radius(d, R, c, a * 1.01)
        f_warm, _ = jkr_general.force(d, 0.0, a_warm, R, 1.0, c)
        assert abs(f_warm - th.force(ah)) <= 1e-8 * th.Fc


@pytest.mark.parametrize("name,a_hat,f_over_fc", TABLE)
def test_universal_table(name, a_hat, f_over_fc):
    R = 1e-3
    th = JKRTheory(W, ES, R)
    d = float(th.delta(a_hat))
    assert d / th.delta_c == pytest.approx(TABLE_DELTA[name], abs=1e-5)  # the spec's 6 digits
    a = jkr_general.contact_radius(d, R, coef_row(), 0.0)
    f, _ = jkr_general.force(d, 0.0, a, R, 1.0, coef_row())
    assert a / th.a0 == pytest.approx(a_hat, abs=1e-9)
    assert abs(f / th.Fc - f_over_fc) <= 1e-8


def test_separation_point():
    # δ = −δ_c: a/a0 = 6^(-2/3) = 0.302853, F = −5/9 F_c; ill-conditioned (see module docstring)
    R = 1e-3
    th = JKRTheory(W, ES, R)
    a = jkr_general.contact_radius(-th.delta_c, R, coef_row(), 0.0)
    f, _ = jkr_general.force(-th.delta_c, 0.0, a, R, 1.0, coef_row())
    assert a / th.a0 == pytest.approx(0.302853, abs=1e-6)
    assert abs(f / th.Fc + 5 / 9) <= 1e-7


def _pair_sim(r1, r2, model="model jkr/general tangential history"):
    sim = make_sim(model, e=1.0)
    place_pair(sim, r1, r2, gap=-1e-6)
    sim.run(1)              # no integrator: nothing moves; the contact flag is set
    return sim


@pytest.mark.parametrize("r1,r2", [(1e-3, 1e-3), (1e-3, 3e-3)])
def test_engine_pair_force_curve(r1, r2):
    """Through the whole engine (neighbour list, composed kernel, history): R* = r1 r2/(r1+r2)."""
    R = r1 * r2 / (r1 + r2)
    th = JKRTheory(W, ES, R)
    sim = _pair_sim(r1, r2)
    for ah in sweep_a_hat(40, start=1e-3):
        set_gap(sim, r1, r2, -float(th.delta(ah)))
        sim.run(0)
        assert abs(normal_force_on_1(sim) - th.force(ah)) <= 1e-8 * th.Fc


def test_engine_wall_force_curve():
    """Particle–wall: R* = r_i, E* from the particle's and the wall type's E, ν."""
    r = 1e-3
    th = JKRTheory(W, ES, r)
    sim = make_sim("model jkr/general tangential history", e=1.0)
    sim.add_particles([[0.0, 0.0, r - 1e-6]], radius=r, density=2500.0)
    sim.add_fix(jkrdem.PlaneWall("floor", "model jkr/general", "zplane", 0.0, material_type=1))
    sim.run(1)
    row = sim.state.index_of([1])[0]
    for ah in sweep_a_hat(40, start=1e-3):
        sim.state.x[row, 2] = r - float(th.delta(ah))
        sim.run(0)
        assert abs(float(sim.extract("f")[0, 2]) - th.force(ah)) <= 1e-8 * th.Fc


def test_simplified_jkr_zero_force_apart_and_jump_at_touch():
    r = 1e-3
    R = r / 2
    th = JKRTheory(W, ES, R)
    sim = _pair_sim(r, r, "model jkr tangential history")
    for gap in (1e-9, 0.0, 0.1 * th.delta_c, 0.5 * th.delta_c):   # δ ≤ 0, also after contact
        set_gap(sim, r, r, gap)
        sim.run(1)
        assert normal_force_on_1(sim) == 0.0
    set_gap(sim, r, r, -1e-10 * th.delta_c)        # δ → 0⁺
    sim.run(0)
    assert abs(normal_force_on_1(sim) / th.Fc + 8 / 9) <= 1e-8
    assert abs(normal_force_on_1(sim) + 4 / 3 * math.pi * W * R) <= 1e-8 * th.Fc


def test_w_from_cohesion_energy_density_is_twice_gamma():
    # γ = 0.05 in make_sim: the pull-off force is 3πγR* = 1.5πwR*
    sim = _pair_sim(1e-3, 1e-3)
    assert sim.pair.coef[0, 0, C.W] == pytest.approx(2 * GAMMA, rel=1e-15)
