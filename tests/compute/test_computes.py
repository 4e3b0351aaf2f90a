"""Global and per-atom computes against values computed from the extracted state."""
import numpy as np
import pytest

from helpers import make_sim
from jkrdem import InputError


def sim_with_group():
    sim = make_sim("model hertz tangential history", gamma=None, boundary=("p", "p", "f"))
    rng = np.random.default_rng(2)
    sim.add_particles(rng.uniform(-0.04, 0.04, (6, 3)), radius=rng.uniform(1e-3, 2e-3, 6),
                      density=2500.0, v=rng.normal(0, 1, (6, 3)), omega=rng.normal(0, 50, (6, 3)))
    sim.define_group("odd", sim.state.index_of([1, 3, 5]))
    sim.state.permute(rng.permutation(6))
    return sim


def test_energies_over_all_and_a_group():
    sim = sim_with_group()
    for line in ("compute ke all ke", "compute er all erotate/sphere", "compute keo odd ke",
                 "compute ero odd erotate/sphere"):
        sim.command(line)
    m, v, r, w = (sim.extract(k) for k in ("mass", "v", "radius", "omega"))
    ke = 0.5 * m * np.sum(v * v, axis=1)
    er = 0.5 * 0.4 * m * r * r * np.sum(w * w, axis=1)
    odd = np.array([0, 2, 4])
    c = sim.computes
    assert c["ke"].compute_scalar(sim) == pytest.approx(ke.sum(), rel=1e-14)
    assert c["er"].compute_scalar(sim) == pytest.approx(er.sum(), rel=1e-14)
    assert c["keo"].compute_scalar(sim) == pytest.approx(ke[odd].sum(), rel=1e-14)
    assert c["ero"].compute_scalar(sim) == pytest.approx(er[odd].sum(), rel=1e-14)
    assert c["ke"].extensive and c["er"].extensive


def test_reduce_modes_scalar_and_vector():
    sim = sim_with_group()
    x, v, r, m = (sim.extract(k) for k in ("x", "v", "radius", "mass"))
    odd = np.array([0, 2, 4])
    sim.command("compute a odd reduce max x vz radius mass")
    sim.command("compute b all reduce min y")
    sim.command("compute c all reduce sum mass")
    sim.command("compute d odd reduce ave vx")
    a = sim.computes["a"]
    assert a.vector_size == 4 and not a.scalar and not a.extensive
    np.testing.assert_array_equal(a.compute_vector(sim),
                                  [x[odd, 0].max(), v[odd, 2].max(), r[odd].max(), m[odd].max()])
    assert sim.computes["b"].compute_scalar(sim) == x[:, 1].min()
    assert sim.computes["c"].compute_scalar(sim) == pytest.approx(m.sum(), rel=1e-14)
    assert sim.computes["c"].extensive
    assert sim.computes["d"].compute_scalar(sim) == pytest.approx(v[odd, 0].mean(), rel=1e-14)


def test_property_atom_per_atom_values_follow_ids():
    sim = sim_with_group()
    sim.command("compute p odd property/atom radius vx")
    p = sim.computes["p"].peratom_by_id(sim)
    r, v = sim.extract("radius"), sim.extract("v")
    np.testing.assert_array_equal(p[[0, 2, 4], 0], r[[0, 2, 4]])
    np.testing.assert_array_equal(p[[0, 2, 4], 1], v[[0, 2, 4], 0])
    assert np.all(p[[1, 3, 5]] == 0)                  # outside the group, as LAMMPS
    sim.command("compute s all reduce sum c_p[1]")
    assert sim.computes["s"].compute_scalar(sim) == pytest.approx(r[[0, 2, 4]].sum())


def test_compute_errors_and_uncompute():
    sim = sim_with_group()
    with pytest.raises(InputError, match="unknown compute style 'temp'") as e:
        sim.command("compute t all temp")
    assert "erotate/sphere" in e.value.allowed
    with pytest.raises(InputError, match="unknown compute reduce mode 'median'"):
        sim.command("compute r all reduce median x")
    with pytest.raises(InputError, match="unknown compute reduce input 'speed'"):
        sim.command("compute r all reduce max speed")
    with pytest.raises(InputError, match="takes no arguments"):
        sim.command("compute k all ke extra")
    with pytest.raises(InputError, match="unknown group"):
        sim.command("compute k nobody ke")
    with pytest.raises(InputError, match="compute 'nope', which is not defined"):
        sim.command("compute r all reduce sum c_nope")
    sim.command("compute k all ke")
    with pytest.raises(InputError, match="in use already"):
        sim.command("compute k all ke")
    sim.command("uncompute k")
    assert "k" not in sim.computes
    with pytest.raises(InputError, match="unknown compute ID 'k'"):
        sim.command("uncompute k")
    with pytest.raises(InputError, match="not available in jkrdem"):
        sim.command("compute pl all pair/gran/local pos torque")
    with pytest.raises(InputError, match="unknown compute pair/gran/local keyword 'forces'") as e:
        sim.command("compute pl all pair/gran/local pos forces")
    assert e.value.suggestion == "force"
