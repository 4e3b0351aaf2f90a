"""``cohesion sjkr`` and ``sjkr2`` (contact-models.md §7, LIGGGHTS-PUBLIC semantics): an extra
attractive normal force F = k·A while the spheres overlap, k = cohesionEnergyDensity [J/m³].

    sjkr   pair: A = −(π/4)(d−r_i−r_j)(d+r_i−r_j)(d−r_i+r_j)(d+r_i+r_j)/d²    wall: A = π(r² − d²)
    sjkr2  pair: A = 2π δ (2R*)                                            wall: A = 2π r δ

The spheres are at rest and e = 1, so the rest of the normal force is the Hertz spring
(4/3)E*·sqrt(R*δ)·δ, computed here independently; the cohesive part is the difference.
"""
import math

import numpy as np
import pytest

import jkrdem
from helpers import E, NU, e_star, make_sim, place_pair
from jkrdem.contact.model import parse_model
from jkrdem.walls import PlaneWall

K = 3.0e5                # cohesionEnergyDensity (the LIGGGHTS cohesion tutorial's value)
R1, R2 = 1e-3, 1.5e-3
WALL_ES = E / (2 * (1 - NU ** 2))


def sjkr_sim(model: str, **kw):
    sim = make_sim(model, e=1.0, gamma=None, **kw)
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[K]])
    return sim


def hertz(delta, r_star, es):
    return 4.0 / 3.0 * es * math.sqrt(r_star * delta) * delta


def area_sjkr(d, ri, rj):
    return -math.pi / 4 * ((d - ri - rj) * (d + ri - rj) * (d - ri + rj) * (d + ri + rj)) / d ** 2


@pytest.mark.parametrize("cohesion", ["sjkr", "sjkr2"])
@pytest.mark.parametrize("delta", [1e-6, 2e-5, 1e-4])
def test_pair_cohesion_is_k_times_the_contact_area(cohesion, delta):
    """1e-10 relative: the cohesive force is k·A evaluated in double precision; subtracting
    the Hertz part loses at most |F_hertz|/(kA)·1e-16 ≤ 1e-15 here."""
    sim = sjkr_sim(f"model hertz tangential history cohesion {cohesion}")
    place_pair(sim, R1, R2, gap=-delta)
    sim.run(0)
    r_star = R1 * R2 / (R1 + R2)
    d = R1 + R2 - delta
    area = area_sjkr(d, R1, R2) if cohesion == "sjkr" else 2 * math.pi * delta * 2 * r_star
    fn = -float(sim.extract("f")[0, 0])                  # on sphere 1, positive = repulsive
    cohesive = hertz(delta, r_star, e_star()) - fn
    assert cohesive == pytest.approx(K * area, rel=1e-10)
    # and the sphere–sphere area is the intersection circle π a² (a from the two caps)
    if cohesion == "sjkr":
        x = (d ** 2 - R2 ** 2 + R1 ** 2) / (2 * d)
        assert area == pytest.approx(math.pi * (R1 ** 2 - x ** 2), rel=1e-9)


@pytest.mark.parametrize("cohesion", ["sjkr", "sjkr2"])
def test_wall_cohesion_is_k_times_the_contact_area(cohesion):
    """A sphere at distance d = r − δ from a plane wall (R* = r): A = π(r² − d²) (sjkr) or
    2π r δ (sjkr2, LIGGGHTS' wall branch). 1e-10 relative, as for pairs."""
    delta = 2e-5
    model = f"model hertz tangential history cohesion {cohesion}"
    sim = sjkr_sim(model)
    d = R1 - delta
    sim.add_particles([[0.0, 0.0, d]], radius=R1, density=2500.0)
    sim.add_fix(PlaneWall("floor", model, "zplane", 0.0, material_type=1))
    sim.run(0)
    area = math.pi * (R1 ** 2 - d ** 2) if cohesion == "sjkr" else 2 * math.pi * R1 * delta
    cohesive = hertz(delta, R1, WALL_ES) - float(sim.extract("f")[0, 2])
    assert cohesive == pytest.approx(K * area, rel=1e-10)


def test_no_cohesion_once_apart():
    sim = sjkr_sim("model hertz tangential history cohesion sjkr")
    place_pair(sim, R1, R2, gap=1e-9)
    sim.run(0)
    assert np.all(sim.extract("f") == 0.0)


@pytest.mark.parametrize("reduce", ["off", "on"])
def test_tangential_reduce_decides_what_friction_sees(reduce):
    """A pair at rest but sliding tangentially (sphere 2 given v_y, positions held: no
    integrator) reaches the Coulomb limit μ|F_n,c|. tangential_reduce off: F_n,c = k_n δ (the
    cohesion is not seen); on: F_n,c = k_n δ − kA (LIGGGHTS-PUBLIC: sidata.Fn += Fn_coh).
    1e-10 relative."""
    mu, delta = 0.4, 2e-5
    model = f"model hertz tangential history cohesion sjkr tangential_reduce {reduce}"
    sim = make_sim(model, e=1.0, mu=mu, gamma=None)
    sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[K]])
    place_pair(sim, R1, R2, gap=-delta)
    sim.state.v[sim.state.index_of([2])[0]] = (0.0, 0.1, 0.0)
    sim.dt = 1e-6
    sim.run(200)
    r_star = R1 * R2 / (R1 + R2)
    d = R1 + R2 - delta
    fn_c = hertz(delta, r_star, e_star())
    if reduce == "on":
        fn_c -= K * area_sjkr(d, R1, R2)
    ft = sim.extract("f")[0, 1]     # sphere 1 is dragged along +y by sphere 2
    assert ft == pytest.approx(mu * abs(fn_c), rel=1e-10)


def test_sjkr_with_jkr_is_refused():
    for normal in ("jkr", "jkr/general"):
        with pytest.raises(jkrdem.InputError) as err:
            parse_model(f"model {normal} tangential history cohesion sjkr")
        text = str(err.value)
        assert err.value.token == "sjkr" and "cannot be combined with model" in text
        assert "allowed: off, bond" in text
