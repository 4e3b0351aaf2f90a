import numpy as np
import pytest

import jkrdem
from jkrdem.core.box import Box
from jkrdem.core.state import ParticleState


def test_state_grows_and_keeps_everything():
    s = ParticleState(capacity=2)
    x = np.random.default_rng(0).random((50, 3))
    ids = s.add(x[:3], radius=1.0, density=2.0)
    s.add_field("extra", (2,))
    s.field("extra")[:] = [[1, 2], [3, 4], [5, 6]]
    s.add(x[3:], radius=np.linspace(1, 2, 47), density=3.0, type=1)
    assert s.n == 50 and s.x.shape == (50, 3)
    assert np.array_equal(s.x, x)
    assert np.array_equal(s.field("extra")[:3], [[1, 2], [3, 4], [5, 6]])
    assert np.all(s.field("extra")[3:] == 0)
    assert list(ids) == [1, 2, 3] and s.id[-1] == 50
    assert s.mass[0] == pytest.approx(2.0 * 4 / 3 * np.pi)


def test_permute_moves_every_field_and_by_id_undoes_it():
    s = ParticleState()
    rng = np.random.default_rng(1)
    s.add(rng.random((20, 3)), radius=rng.uniform(1, 2, 20), density=1.0)
    s.add_field("h", (5,))
    s.field("h")[:, 0] = s.id
    before = {name: s.by_id(name) for name in ("x", "radius", "mass", "h")}
    version = s.layout_version
    s.permute(rng.permutation(20))
    assert s.layout_version != version
    assert np.array_equal(s.field("h")[:, 0], s.id)      # the extra field moved with the rows
    for name, arr in before.items():
        assert np.array_equal(s.by_id(name), arr)


def _state_with_an_extra_field(n: int, seed: int):
    """n particles with random places and radii and a per-atom field of two columns; and
    those three fields by id, to check that rows that moved took every field along."""
    rng = np.random.default_rng(seed)
    s = ParticleState()
    s.add(rng.random((n, 3)), radius=rng.random(n) + 0.5, density=2.0)
    s.add_field("extra", (2,))
    s.field("extra")[:] = rng.random((n, 2))
    return s, {name: s.by_id(name) for name in ("x", "radius", "extra")}


@pytest.mark.parametrize("keep_order", [True, False])
def test_remove_takes_every_field_along_in_either_order(keep_order):
    s, before = _state_with_an_extra_field(40, 3)
    gone = np.array([0, 3, 4, 17, 38, 39])
    gone_ids = s.id[gone].copy()
    version = s.layout_version
    s.remove(gone, keep_order=keep_order)
    assert s.n == 34 and s.layout_version > version
    kept = ~np.isin(np.arange(1, 41), gone_ids)
    assert np.array_equal(np.sort(s.id), np.arange(1, 41)[kept])
    for name, values in before.items():
        assert np.array_equal(s.by_id(name), values[kept])
    if keep_order:
        assert np.all(np.diff(s.id) > 0)
    else:   # the holes below the new end took the survivors past it, in order
        assert list(s.id[[0, 3, 4, 17]]) == [35, 36, 37, 38]


def test_duplicate_ids_refused():
    s = ParticleState()
    s.add([[0, 0, 0]], 1.0, 1.0, ids=[5])
    with pytest.raises(jkrdem.InputError):
        s.add([[1, 0, 0]], 1.0, 1.0, ids=[5])


def test_boundary_styles():
    b = Box((0, 0, 0), (1, 2, 3), ("p", "f", "m"))
    assert b.periodic.tolist() == [True, False, False]
    assert b.fixed.tolist() == [False, True, False]
    # 'm' follows the particles but never shrinks below the initial bounds
    b.shrink_wrap(np.array([[0.5, 1.0, 5.0]]), np.array([0.1]))
    # around the centre, as LAMMPS: not the sphere (5.1), padded by 1e-4 of the initial length
    assert b.hi[2] == pytest.approx(5.0 + 3e-4) and b.lo[2] == 0.0
    s = Box((0, 0, 0), (1, 1, 2), ("s", "s", "s"))
    s.shrink_wrap(np.array([[0.5, 0.2, 1.0], [0.5, 0.4, 1.0]]), np.array([0.1, 0.1]))
    assert s.lo.tolist() == pytest.approx([0.5 - 1e-4, 0.2 - 1e-4, 1.0 - 2e-4])
    assert s.hi.tolist() == pytest.approx([0.5 + 1e-4, 0.4 + 1e-4, 1.0 + 2e-4])
    with pytest.raises(jkrdem.InputError) as ei:
        Box((0, 0, 0), (1, 1, 1), ("p", "q", "f"))
    assert "q" in str(ei.value)


def test_shrink_wrapped_axis_lets_particles_fly():
    """boundary p p m: a particle thrown upwards leaves the initial box without an error."""
    sim = jkrdem.Simulation(quiet=True)
    sim.create_box((0, 0, 0), (0.01, 0.01, 0.01), 1, boundary=("p", "p", "m"))
    sim.add_particles([[0.005, 0.005, 0.005]], radius=1e-4, density=2500.0, v=[[0, 0, 1.0]])
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-4
    sim.run(200)
    assert sim.extract("x")[0, 2] == pytest.approx(0.025)
    assert sim.box.hi[2] >= 0.0251 - 1e-3      # grown at the rebuilds


def test_swap_trades_two_sets_of_rows_with_every_field():
    s, before = _state_with_an_extra_field(12, 5)
    version = s.layout_version
    s.swap(np.array([0, 1, 5]), np.array([11, 7, 6]))
    assert s.layout_version > version
    assert list(s.id) == [12, 8, 3, 4, 5, 7, 6, 2, 9, 10, 11, 1]
    for name, values in before.items():
        assert np.array_equal(s.by_id(name), values)
