"""compute com, ke/atom, contact/atom and contact/atom/gran against independent values:
numpy over the extracted state, the group functions, and sphere packings whose coordination is
known by construction.

Tolerances: rel 1e-12 where the same doubles are summed in another order (a few ulps); the
counts are integers and compared exactly.
"""
import itertools

import numpy as np
import pytest

from helpers import W, JKRTheory, e_star, make_sim, place_pair, set_gap
from jkrdem import InputError

REL = 1e-12
R = 1e-3


def random_sim():
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "p", "f"))
    rng = np.random.default_rng(11)
    n = 8
    sim.add_particles(rng.uniform(-0.04, 0.04, (n, 3)), radius=rng.uniform(1e-3, 2e-3, n),
                      density=2500.0, v=rng.normal(0, 1, (n, 3)))
    sim.define_group("low", sim.state.index_of([1, 2, 3]))
    sim.state.permute(rng.permutation(n))
    sim.command("variable unused delete")              # starts the script layer (variables)
    return sim


def test_com_is_the_unwrapped_mass_weighted_mean_and_equals_xcm():
    sim = random_sim()
    # as if particles 2 and 5 had crossed periodic faces: com must count their images
    rows = sim.state.index_of([2, 5])
    sim.state.image[rows] = [[1, 0, 0], [-2, 1, 0]]
    sim.command("compute c all com")
    sim.command("compute cl low com")
    m, x, image = sim.extract("mass"), sim.extract("x"), sim.extract("image")
    xu = x + image * sim.box.length
    c = sim.computes["c"]
    assert c.vector_size == 3 and not c.scalar and not c.extensive
    np.testing.assert_allclose(c.compute_vector(sim), (m[:, None] * xu).sum(0) / m.sum(),
                               rtol=REL)
    low = np.arange(3)
    np.testing.assert_allclose(sim.computes["cl"].compute_vector(sim),
                               (m[low, None] * xu[low]).sum(0) / m[low].sum(), rtol=REL)
    for d, axis in enumerate("xyz"):
        assert sim.variables.evaluate(f"c_c[{d + 1}]") == \
            pytest.approx(sim.variables.evaluate(f"xcm(all,{axis})"), rel=REL)
        assert sim.variables.evaluate(f"c_cl[{d + 1}]") == \
            pytest.approx(sim.variables.evaluate(f"xcm(low,{axis})"), rel=REL)


def test_ke_atom_sums_to_compute_ke_and_is_zero_outside_the_group():
    sim = random_sim()
    for line in ("compute ka all ke/atom", "compute kl low ke/atom", "compute ke all ke",
                 "compute kel low ke", "compute sum all reduce sum c_ka",
                 "compute suml all reduce sum c_kl"):
        sim.command(line)
    m, v = sim.extract("mass"), sim.extract("v")
    ke = 0.5 * m * (v * v).sum(1)
    ka = sim.computes["ka"].peratom_by_id(sim)
    kl = sim.computes["kl"].peratom_by_id(sim)
    np.testing.assert_allclose(ka, ke, rtol=REL)
    np.testing.assert_allclose(kl[:3], ke[:3], rtol=REL)
    assert kl[3:].tolist() == [0.0] * 5
    c = sim.computes
    assert c["sum"].compute_scalar(sim) == pytest.approx(c["ke"].compute_scalar(sim), rel=REL)
    assert c["suml"].compute_scalar(sim) == pytest.approx(c["kel"].compute_scalar(sim), rel=REL)
    assert sim.variables.evaluate("ke(low)") == pytest.approx(ke[:3].sum(), rel=REL)


def cubic_packing(n=3, overlap=1e-3):
    """n^3 equal spheres on a simple cubic lattice, neighbours overlapping by ``overlap`` of
    the diameter: each touches its lattice neighbours only (diagonals are 41 % farther)."""
    sim = make_sim("model hertz tangential history", gamma=None)
    d = 2 * R * (1 - overlap)
    ijk = np.array(list(itertools.product(range(n), repeat=3)))
    sim.add_particles(ijk * d, radius=R, density=2500.0)
    # coordination by construction: one neighbour per lattice direction not on a face
    coord = sum((ijk[:, a] > 0).astype(int) + (ijk[:, a] < n - 1) for a in range(3))
    return sim, coord


def test_contact_atom_on_a_cubic_packing_and_twice_the_local_rows():
    sim, coord = cubic_packing()
    assert sorted(set(coord.tolist())) == [3, 4, 5, 6]        # corners, edges, faces, centre
    sim.command("compute ca all contact/atom")
    sim.command("compute cg all contact/atom/gran")
    sim.command("compute pl all pair/gran/local id")
    sim.command("compute total all reduce sum c_ca")
    sim.state.permute(np.random.default_rng(3).permutation(sim.state.n))
    sim.run(0)
    ca = sim.computes["ca"].peratom_by_id(sim)
    assert ca.tolist() == coord.tolist()
    assert sim.computes["cg"].peratom_by_id(sim).tolist() == coord.tolist()
    rows = sim.computes["pl"].compute_local(sim).shape[0]
    assert rows == 3 * 3 * 3 * 2 == 54                           # lattice bonds of 3x3x3
    assert sim.computes["total"].compute_scalar(sim) == 2 * rows


def test_contact_atom_before_a_run_and_after_particles_were_added():
    """No contact data for the particles yet: zeros, not a read past the neighbour list."""
    sim, coord = cubic_packing(n=2)
    sim.command("compute ca all contact/atom")
    assert sim.computes["ca"].compute_peratom(sim).tolist() == [0.0] * 8    # no run yet
    sim.run(0)
    assert sim.computes["ca"].peratom_by_id(sim).tolist() == [3] * 8
    sim.add_particles([[0.02, 0.02, 0.02]], radius=R, density=2500.0)
    assert sim.computes["ca"].compute_peratom(sim).tolist() == [0.0] * 9
    sim.run(0)
    assert sim.computes["ca"].peratom_by_id(sim).tolist() == [3] * 8 + [0]


def test_contact_atom_counts_partners_outside_the_group_but_not_its_outsiders():
    sim, coord = cubic_packing()
    ids = sim.state.id.copy()
    sim.define_group("centre", sim.state.index_of([14]))       # ijk (1,1,1): 6 contacts
    sim.command("compute ca centre contact/atom")
    sim.run(0)
    ca = sim.computes["ca"].peratom_by_id(sim)
    assert ca[13] == 6 and np.count_nonzero(ca) == 1 and ids.size == 27


def test_contact_atom_ring_through_a_periodic_boundary():
    """Six spheres in a ring closed through the periodic x faces: each touches two."""
    n, d = 6, 2 * R * (1 - 1e-3)
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "f", "f"),
                   lo=(0, -0.01, -0.01), hi=(n * d, 0.01, 0.01))
    sim.add_particles([[(k + 0.5) * d, 0, 0] for k in range(n)], radius=R, density=2500.0)
    sim.command("compute ca all contact/atom")
    sim.command("compute pl all pair/gran/local id")
    sim.run(0)
    assert sim.computes["ca"].peratom_by_id(sim).tolist() == [2] * n
    local = sim.computes["pl"].compute_local(sim)
    assert local.shape[0] == n and local[:, 2].sum() == 1        # one pair across the face


def test_contact_atom_counts_a_jkr_neck_as_touching():
    th = JKRTheory(W, e_star(), R / 2)
    sim = make_sim("model jkr/general tangential history", e=1.0)
    place_pair(sim, R, R, gap=-1e-5)
    sim.command("compute ca all contact/atom")
    sim.command("compute pl all pair/gran/local delta neck")
    sim.run(1)                                  # in contact: the neck is formed
    set_gap(sim, R, R, 0.5 * th.delta_c)        # pulled apart, still held by the neck
    sim.run(1)
    local = sim.computes["pl"].compute_local(sim)
    assert local.shape == (1, 2) and local[0, 0] < 0 and local[0, 1] == 1
    assert sim.computes["ca"].peratom_by_id(sim).tolist() == [1, 1]
    set_gap(sim, R, R, 3 * th.delta_c)          # past the pull-off distance: no contact
    sim.run(1)
    assert sim.computes["ca"].peratom_by_id(sim).tolist() == [0, 0]


def test_thermo_variables_and_dump_custom(tmp_path):
    sim, coord = cubic_packing(n=2)
    sim.state.v[:] = np.random.default_rng(5).normal(0, 1e-3, (8, 3))
    for line in ("compute c all com", "compute ka all ke/atom", "compute ca all contact/atom",
                 "variable zc equal c_c[3]", "variable kesum atom c_ka*2",
                 "thermo_style custom step c_c[1] c_c[3] v_zc", "thermo 1",
                 f"dump d all custom 1 {tmp_path}/atoms.txt id c_ka c_ca v_kesum"):
        sim.command(line)
    sim.run(0)
    text = (tmp_path / "atoms.txt").read_text().splitlines()
    head = text.index("ITEM: ATOMS id c_ka c_ca v_kesum")
    rows = np.array([[float(w) for w in line.split()] for line in text[head + 1:head + 9]])
    rows = rows[np.argsort(rows[:, 0])]
    m, v = sim.extract("mass"), sim.extract("v")
    ke = 0.5 * m * (v * v).sum(1)
    np.testing.assert_allclose(rows[:, 1], ke, rtol=1e-6)       # dump text: %g-style digits
    assert rows[:, 2].tolist() == coord.tolist() == [3] * 8
    np.testing.assert_allclose(rows[:, 3], 2 * ke, rtol=1e-6)
    x = sim.extract("x")
    assert sim.get_thermo("c_c[3]") == pytest.approx(x[:, 2].mean(), rel=REL)
    assert sim.variables.number("zc") == pytest.approx(x[:, 2].mean(), rel=REL)


@pytest.mark.parametrize("line, message, suggestion", [
    ("compute c all com extra", "compute com takes no arguments", None),
    ("compute k all ke/atom 1", "compute ke/atom takes no arguments", None),
    ("compute a all contact/atom skn 0", "unknown compute contact/atom keyword 'skn'", "skin"),
    ("compute a all contact/atom skin", "usage: compute ID group contact/atom [skin 0]", None),
    ("compute a all contact/atom skin 0.1", "only skin 0 is available", None),
    ("compute a all contact/atom skin x", "must be a number", None),
    ("compute a all contact/atom/gran skin 0", "takes no arguments", None),
    ("compute a all contact/atm", "unknown compute style 'contact/atm'", "contact/atom"),
    ("compute a nogroup com", "unknown group 'nogroup'", None),
])
def test_bad_arguments(line, message, suggestion):
    sim = random_sim()
    with pytest.raises(InputError) as err:
        sim.command(line)
    assert message in err.value.message
    if suggestion:
        assert err.value.suggestion == suggestion


def test_bad_references():
    sim = random_sim()
    sim.command("compute c all com")
    sim.command("compute ka all ke/atom")
    with pytest.raises(InputError, match="has no global scalar.*use c_c\\[1\\]"):
        sim.variables.evaluate("c_c")
    with pytest.raises(InputError, match="its global vector has 3 values"):
        sim.variables.evaluate("c_c[4]")
    with pytest.raises(InputError, match="per-atom vector: write c_ka"):
        sim.command("compute r all reduce sum c_ka[1]")
    sim.command("compute skin0 all contact/atom skin 0")       # LIGGGHTS' default, accepted
    assert sim.computes["skin0"].peratom_cols == 0
