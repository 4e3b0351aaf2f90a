"""Size collections (neighbor multi): the list of a polydisperse system equals brute force for
every way of splitting the particles, history is carried exactly when the split changes, and
the build is one pass in the common case."""
from __future__ import annotations

import numpy as np
import pytest

from jkrdem import InputError, NVESphere, Simulation
from jkrdem.neighbor.collections import CollectionSpec, make_grids
from .test_neighbor import SKIN, brute_force_pairs, listed_pairs, materials, history_dict

MODEL = "model hertz tangential history"


def poly_sim(boundary, n=600, ratio=10.0, side=0.03, seed=3, big=4):
    """Small spheres (r 0.4–0.8 mm) with a few spheres ``ratio`` times larger, random and
    overlapping, some outside the periodic box (the build must wrap them)."""
    rng = np.random.default_rng(seed)
    sim = Simulation("si", quiet=True)
    sim.create_box((0, 0, 0), (side, 1.1 * side, 1.2 * side), ntypes=2, boundary=boundary)
    length = sim.box.length
    periodic = np.array([b == "p" for b in boundary])
    r = rng.uniform(0.4e-3, 0.8e-3, n)
    r[:big] = 0.4e-3 * ratio
    r[big:2 * big] = rng.uniform(1.2e-3, 2.5e-3, big)      # and some in between
    x = rng.uniform(0, 1, (n, 3)) * length
    x += np.where(periodic, rng.integers(-1, 2, (n, 3)), 0) * length
    types = np.where(r > 1e-3, 2, 1)
    sim.add_particles(x, radius=r, density=2500.0, type=types)
    sim.set_property("youngsModulus", "peratomtype", [1e7, 1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25, 0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[0.5, 0.5], [0.5, 0.5]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[0.5, 0.5], [0.5, 0.5]])
    sim.set_neighbor(SKIN)
    sim.set_pair_model(MODEL)
    return sim


SPECS = {
    "auto": CollectionSpec(),
    "interval": CollectionSpec.interval([1.2e-3, 2.0e-3, 5.0e-3, 8.0e-3]),
    "type": CollectionSpec.types([[1], [2]]),
}


@pytest.mark.parametrize("boundary", [("p", "p", "p"), ("f", "f", "f"), ("p", "p", "f")])
@pytest.mark.parametrize("spec", list(SPECS))
def test_polydisperse_pairs_match_brute_force(boundary, spec):
    sim = poly_sim(boundary)
    sim.neighbor.collections = SPECS[spec]
    sim.run(0)
    grids = sim.neighbor.grids
    assert grids.count == {"auto": 3, "interval": 4, "type": 2}[spec]
    s = sim.state
    periodic = np.array([b == "p" for b in boundary])
    listed, count = listed_pairs(sim)
    sure, border = brute_force_pairs(s.x, s.radius, s.id, sim.box.length, periodic, SKIN)
    assert count == len(listed), "a pair is listed twice"
    assert sure - listed == set(), "pairs missing from the list"
    assert listed - sure - border == set(), "pairs listed that are beyond the cutoff"
    big_ids = set(s.id[s.radius > 3e-3].tolist())
    assert sum(1 for p in sure if p[0] in big_ids or p[1] in big_ids) > 20


def test_collections_follow_the_sizes():
    r = np.array([1.0, 1.5, 2.1, 4.5, 9.9, 10.0]) * 1e-3
    t = np.ones(6, dtype=np.int32)
    g = make_grids(CollectionSpec(), r, t, np.zeros(3), np.full(3, 0.2), 1e-4)
    assert g.coll.tolist() == [0, 0, 1, 2, 3, 3]           # radius classes of width 2
    assert np.allclose(g.rmax, [1.5e-3, 2.1e-3, 4.5e-3, 10e-3])
    # a grid's cells are at least that collection's cutoff 2 r_max + extra
    assert np.all(0.2 / g.ncell >= (2 * g.rmax + 1e-4)[:, None] - 1e-15)
    mono = make_grids(CollectionSpec(), np.full(5, 1e-3), t[:5], np.zeros(3), np.full(3, 0.2), 0)
    assert mono.count == 1
    iv = CollectionSpec.interval([2.5e-3, 30e-3])           # diameters: 2, 3, 4.2 mm ... 20 mm
    assert iv.assign(r, t).tolist() == [0, 1, 1, 1, 1, 1]
    with pytest.raises(InputError, match="larger than the largest"):
        CollectionSpec.interval([2.5e-3]).assign(r, t)
    with pytest.raises(InputError, match="must increase"):
        CollectionSpec.interval([2e-3, 1e-3])
    with pytest.raises(InputError, match=r"type\(s\) \[2\]"):
        CollectionSpec.types([[1]]).assign(r, np.array([1, 2, 1, 1, 1, 1]))


def test_history_is_carried_when_a_new_size_class_appears():
    """Contacts keep their springs exactly when an inserted large sphere changes the split
    from one grid to several (and particles are re-sorted)."""
    rng = np.random.default_rng(5)
    sim = Simulation("si", quiet=True)
    a, cells = 1.98e-3, 6
    side = cells * a
    sim.create_box((0, 0, 0), (side, side, 4 * side), ntypes=1, boundary=("p", "p", "f"))
    g = np.stack(np.meshgrid(*[np.arange(cells)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = (g + 0.5) * a
    n = x.shape[0]
    sim.add_particles(x, radius=rng.uniform(0.995e-3, 1.005e-3, n), density=2500.0,
                      v=rng.normal(0, 0.1, (n, 3)), omega=rng.normal(0, 50.0, (n, 3)))
    materials(sim)
    sim.set_neighbor(0.2e-3)
    sim.set_pair_model(MODEL)
    sim.add_fix(NVESphere("nve"))
    sim.dt = 1e-6
    sim.run(20)
    assert sim.neighbor.grids.count == 1
    before = history_dict(sim)
    assert len(before) > 100
    sim.add_particles([[side / 2, side / 2, 3 * side]], radius=2.5e-3, density=2500.0)
    sim.neighbor.sort_every = 1          # re-sort at this build too
    sim.neighbor._steps_since_sort = 1
    sim.neighbor.build(sim.state, sim.box)
    assert sim.neighbor.grids.count == 2
    assert history_dict(sim) == before


def test_one_pass_when_the_guess_fits_and_exact_when_it_does_not():
    from jkrdem.neighbor import cells
    sim = poly_sim(("p", "p", "p"))
    sim.run(0)
    nl, s, box = sim.neighbor, sim.state, sim.box
    g = nl.grids
    ref = (nl.start.copy(), nl.j.copy(), nl.image.copy())
    for guess, chunks in ((0.0, 3), (1000.0, 1), (nl.n_pairs / s.n, 7)):
        start, j, image, _ = cells.build_half_list(s.x, s.radius, g, box.periodic, box.length,
                                                   nl.reach + nl.skin, chunks, guess)
        assert np.array_equal(start, ref[0]) and np.array_equal(j, ref[1])
        assert np.array_equal(image, ref[2])


def test_forces_do_not_depend_on_the_split():
    """The same pairs, so the same forces (to round-off of the summation order), with one grid
    and with size collections; JKR necks included (jkr/general reaches beyond touch)."""
    forces = []
    for spec in (None, CollectionSpec(), CollectionSpec.interval([1.2e-3, 2e-3, 5e-3, 8e-3])):
        sim = poly_sim(("p", "p", "f"), n=400)
        sim.set_property("cohesionEnergyDensity", "peratomtypepair", [[0.05, 0.05], [0.05, 0.05]])
        sim.set_pair_model("model jkr/general tangential history")
        sim.add_fix(NVESphere("nve"))
        sim.dt = 1e-7
        if spec is None:
            import jkrdem.neighbor.collections as C
            old, C.AUTO_RATIO = C.AUTO_RATIO, 1e9       # force one grid
            try:
                sim.run(50)
            finally:
                C.AUTO_RATIO = old
            assert sim.neighbor.grids.count == 1
        else:
            sim.neighbor.collections = spec
            sim.run(50)
            assert sim.neighbor.grids.count > 1
        forces.append(sim.extract("f"))
    scale = np.abs(forces[0]).max()
    for f in forces[1:]:
        assert np.abs(f - forces[0]).max() <= 1e-12 * scale


def test_script_commands_set_the_collections(tmp_path):
    from jkrdem.io.restart import read_restart, write_restart
    sim = poly_sim(("p", "p", "f"), n=100)
    sim.command("neighbor 0.001 multi")
    sim.command("neigh_modify collection/interval 3 0.002 0.006 0.01")
    sim.command("atom_modify sort 250 0.0")
    nl = sim.neighbor
    assert nl.style == "multi" and nl.collections.bounds == (0.002, 0.006, 0.01)
    assert nl.sort_every == 250
    sim.run(5)
    assert nl.grids.count == 3
    write_restart(sim, tmp_path / "r.h5")
    again = Simulation("si", quiet=True)
    read_restart(again, tmp_path / "r.h5")
    assert again.neighbor.collections == nl.collections and again.neighbor.style == "multi"
    assert again.neighbor.sort_every == 250
    assert np.array_equal(again.neighbor._cell_factor, nl._cell_factor)
    sim.command("neighbor 0.001 bin")       # back to automatic collections
    assert sim.neighbor.collections.mode == "auto"
    with pytest.raises(InputError, match="multi"):
        sim.command("neigh_modify collection/type 2 1 2")


def test_history_carried_in_place_when_no_row_moved(monkeypatch):
    """A rebuild with the rows where they were (no sort, no insertion) finds every old row
    among the entries of the same rows, without the id-keyed sort; the result is the same."""
    from jkrdem.neighbor import carry
    from .test_neighbor import sheared_sim
    sim = sheared_sim()
    before = history_dict(sim)
    assert len(before) > 100
    monkeypatch.setattr(carry, "restore", None)        # the id path would fail now
    monkeypatch.setattr(carry, "collect", None)
    for _ in range(3):
        sim.neighbor.force_rebuild()
        sim.neighbor.build(sim.state, sim.box)
    assert history_dict(sim) == before


def test_the_log_says_how_the_particles_were_split():
    sim = poly_sim(("p", "p", "f"), n=200)
    sim.run(0)
    lines = [m for m in sim.messages if m.startswith("neighbour list:")]
    assert lines == ["neighbour list: skin 0.001, 4 size collections (largest radii 0.0008, "
                     "0.00124, 0.00222, 0.004), one cell grid each, as LAMMPS neighbor multi"]
