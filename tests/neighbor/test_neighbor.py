"""The Verlet neighbour list: the pair set against brute force, the periodic-size check,
contact history carried across reorders and rebuilds, and the skin/2 rebuild criterion."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from jkrdem import InputError, NVESphere, Simulation
from jkrdem.contact.history import ACTIVE, XI0, XI1, XI2

MODEL = "model hertz tangential history"
SKIN = 1e-3                    # the SI default skin; set explicitly so the tests do not rely on it


def materials(sim, e=0.5, mu=0.5):
    sim.set_property("youngsModulus", "peratomtype", [1e7])
    sim.set_property("poissonsRatio", "peratomtype", [0.25])
    sim.set_property("coefficientRestitution", "peratomtypepair", [[e]])
    sim.set_property("coefficientFriction", "peratomtypepair", [[mu]])


def decode(code):
    """Image code (sx+1)*9 + (sy+1)*3 + (sz+1) -> (sx, sy, sz), as documented in cells.py."""
    code = int(code)
    return (code // 9 - 1, (code // 3) % 3 - 1, code % 3 - 1)


def listed_pairs(sim):
    """{(lower id, higher id, image shift seen from the lower id)} from the CSR half list, and
    the number of entries (to catch duplicates)."""
    nl, ids = sim.neighbor, sim.state.id
    out, count = set(), 0
    for i in range(sim.state.n):
        for k in range(nl.start[i], nl.start[i + 1]):
            j = int(nl.j[k])
            s = decode(nl.image[k])
            a, b = int(ids[i]), int(ids[j])
            if a > b:                                   # seen from the other side: flip
                a, b, s = b, a, tuple(-c for c in s)
            out.add((a, b, s))
            count += 1
    return out, count


def brute_force_pairs(x, radius, ids, length, periodic, skin, margin=1e-12):
    """O(N²) minimum-image search: pairs closer than r_i + r_j + skin. Pairs within ``margin``
    (relative) of the cutoff are returned separately: round-off may decide either way."""
    n = x.shape[0]
    sure, border = set(), set()
    for i in range(n):
        d = x[i] - x                                    # x_i − x_j for all j
        shift = np.where(periodic, -np.round(d / length), 0.0)
        d = d + shift * length
        dist = np.sqrt(np.sum(d * d, axis=1))
        cut = radius[i] + radius + skin
        for j in np.flatnonzero(dist < cut * (1 + margin)):
            if ids[j] <= ids[i]:
                continue
            key = (int(ids[i]), int(ids[j]), tuple(int(c) for c in shift[j]))
            (border if dist[j] > cut[j] * (1 - margin) else sure).add(key)
    return sure, border


def random_sim(boundary, n=500, side=0.02, seed=0, skin=SKIN, outside=True):
    rng = np.random.default_rng(seed)
    sim = Simulation("si", quiet=True)
    sim.create_box((0, 0, 0), (side, 1.1 * side, 1.2 * side), ntypes=1, boundary=boundary)
    length = sim.box.length
    periodic = np.array([b == "p" for b in boundary])
    radius = rng.uniform(0.5e-3, 1.5e-3, n)
    x = rng.uniform(0.0, 1.0, (n, 3)) * length
    if outside:
        # on periodic axes put some particles one or two periods outside: the build must wrap
        # them and the pair set must not change
        x += np.where(periodic, rng.integers(-2, 3, (n, 3)), 0) * length
    sim.add_particles(x, radius=radius, density=2500.0)
    materials(sim)
    sim.set_neighbor(skin)
    sim.set_pair_model(MODEL)
    return sim


@pytest.mark.parametrize("boundary", [("p", "p", "p"), ("f", "f", "f"), ("p", "p", "f"),
                                      ("f", "p", "f")])
@pytest.mark.parametrize("side", [0.02, 0.0085])   # 0.0085: 2 cells per axis (cutoff 4 mm)
def test_pairs_match_brute_force(boundary, side):
    n = 500 if side > 0.01 else 120
    sim = random_sim(boundary, n=n, side=side)
    sim.run(0)
    assert sim.neighbor.reach == 0.0             # hertz contacts end at touch
    s = sim.state
    periodic = np.array([b == "p" for b in boundary])
    # the build wrapped every particle into the box
    assert np.all((s.x >= sim.box.lo) & (s.x < sim.box.hi) | ~periodic)
    listed, count = listed_pairs(sim)
    sure, border = brute_force_pairs(s.x, s.radius, s.id, sim.box.length, periodic, SKIN)
    assert count == len(listed), "a pair is listed twice"
    assert sure - listed == set(), "pairs missing from the list"
    assert listed - sure - border == set(), "pairs listed that are beyond the cutoff"
    assert len(sure) > n                          # dense enough that the test means something
    if periodic.any():
        assert any(p[2] != (0, 0, 0) for p in sure)   # and crosses the periodic boundary
    # the stored shift vectors are the image counts times the box length
    for code in np.unique(sim.neighbor.image):
        expected = np.array(decode(code)) * sim.box.length * periodic
        assert np.allclose(sim.neighbor.shifts[code], expected, rtol=0, atol=1e-15)


def test_periodic_box_shorter_than_twice_the_cutoff_is_refused():
    sim = Simulation("si", quiet=True)
    # cutoff = largest diameter 2 mm + skin 1 mm = 3 mm; the x period 5 mm < 6 mm
    sim.create_box((0, 0, 0), (0.005, 0.02, 0.02), ntypes=1, boundary=("p", "f", "f"))
    sim.add_particles([[0.0025, 0.01, 0.01]], radius=1e-3, density=2500.0)
    materials(sim)
    sim.set_neighbor(SKIN)
    sim.set_pair_model(MODEL)
    with pytest.raises(InputError) as err:
        sim.run(0)
    text = str(err.value)
    assert "periodic box length" in text and "along x" in text
    assert "twice the neighbour cutoff" in text and "0.003" in text


def test_periodic_box_just_over_twice_the_cutoff_is_accepted():
    sim = Simulation("si", quiet=True)
    length = 0.00601                             # cutoff 3 mm, two cells along x
    sim.create_box((0, 0, 0), (length, 0.02, 0.02), ntypes=1, boundary=("p", "f", "f"))
    # two spheres 4.01 mm apart directly (beyond the cutoff) that overlap by 0.1 µm through
    # the periodic boundary
    x2 = 0.0005 + length - 2e-3 + 1e-7
    sim.add_particles([[0.0005, 0.01, 0.01], [x2, 0.01, 0.01]], radius=1e-3, density=2500.0)
    materials(sim)
    sim.set_neighbor(SKIN)
    sim.set_pair_model(MODEL)
    sim.run(0)
    assert listed_pairs(sim)[0] == {(1, 2, (1, 0, 0))}
    # the overlap is found through the image: the pair repels (sphere 1 pushed along +x)
    assert sim.extract("f")[0, 0] > 0.0


# -- contact history -------------------------------------------------------------------------
def history_dict(sim):
    """{(lower id, higher id): (ξ oriented from the lower to the higher id, other columns)} of
    the active contacts; also checks that inactive rows are all zero."""
    nl, ids = sim.neighbor, sim.state.id
    out = {}
    for i in range(sim.state.n):
        for k in range(nl.start[i], nl.start[i + 1]):
            row = nl.hist[k]
            if row[ACTIVE] == 0.0:
                assert np.all(row == 0.0)
                continue
            a, b = int(ids[i]), int(ids[nl.j[k]])
            xi = row[[XI0, XI1, XI2]]
            if a > b:
                a, b, xi = b, a, -xi        # stored under (i, j) with id_i > id_j: negated
            rest = np.delete(row, [XI0, XI1, XI2])
            key = (a, b)
            assert key not in out
            out[key] = tuple(xi.tolist()) + tuple(rest.tolist())
    return out


def sheared_sim(seed=1, cells=6):
    """Jittered simple-cubic packing with spacing 0.99 of a diameter (every lattice neighbour
    overlaps, ~3 contacts per particle), random velocities and spins, a few steps run so that
    the tangential springs are loaded."""
    rng = np.random.default_rng(seed)
    sim = Simulation("si", quiet=True)
    a = 1.98e-3
    side = cells * a
    sim.create_box((0, 0, 0), (side, side, side), ntypes=1, boundary=("p", "p", "p"))
    grid = np.array(list(itertools.product(range(cells), repeat=3)), dtype=float)
    x = (grid + 0.5) * a + rng.uniform(-2e-6, 2e-6, grid.shape)
    n = x.shape[0]
    r = rng.uniform(0.995e-3, 1.005e-3, n)
    sim.add_particles(x, radius=r, density=2500.0,
                      v=rng.normal(0, 0.1, (n, 3)), omega=rng.normal(0, 50.0, (n, 3)))
    materials(sim)
    sim.set_neighbor(0.2e-3)
    sim.set_pair_model(MODEL)
    sim.add_fix(NVESphere("nve"))
    sim.dt = 1e-6
    sim.run(20)
    return sim


def test_history_survives_a_random_permutation_and_rebuild():
    sim = sheared_sim()
    before = history_dict(sim)
    assert len(before) > 100
    xis = np.array([v[:3] for v in before.values()])
    assert np.count_nonzero(np.linalg.norm(xis, axis=1)) > 100      # springs are loaded
    rng = np.random.default_rng(7)
    sim.state.permute(rng.permutation(sim.state.n))
    sim.neighbor.build(sim.state, sim.box)
    after = history_dict(sim)
    assert after == before                       # exact: carrying only copies (and negates)
    flipped = sum(1 for i in range(sim.state.n)
                  for k in range(sim.neighbor.start[i], sim.neighbor.start[i + 1])
                  if sim.state.id[i] > sim.state.id[sim.neighbor.j[k]])
    assert flipped > 0                           # some pairs are now stored the other way round


class BuildSpy:
    """Wraps a NeighborList's build to snapshot the history just before and after each build
    (the build sits between the drift and the force evaluation, so nothing else changes it)."""

    def __init__(self, sim, shuffle=None):
        self.sim = sim
        self.shuffle = shuffle              # a Generator: also shuffle the rows before a build
        self.inner = sim.neighbor.build
        self.pairs = []
        self.steps = []
        sim.neighbor.build = self

    def __call__(self, state, box, threads=None):
        before = history_dict(self.sim)
        if self.shuffle is not None:
            state.permute(self.shuffle.permutation(state.n))
        self.inner(state, box, threads)
        self.pairs.append((before, history_dict(self.sim)))
        self.steps.append(self.sim.step)


def test_history_survives_rebuilds_during_a_run():
    sim = sheared_sim(seed=2)
    sim.neighbor.check = False                   # rebuild every step
    # shuffle the rows before every build too, so the list order really changes each time
    spy = BuildSpy(sim, shuffle=np.random.default_rng(3))
    builds = sim.neighbor.builds
    sim.run(15)
    # one build per step; the set-up resumes from the previous run's list (nothing changed)
    assert sim.neighbor.builds == builds + 15
    assert len(spy.pairs) == 15
    for before, after in spy.pairs:
        assert len(before) > 100
        assert after == before
    # and the springs kept growing over the rebuilds (history was not reset to zero)
    first, last = spy.pairs[0][0], spy.pairs[-1][1]
    common = [k for k in first if k in last]
    assert len(common) > 50
    grown = sum(np.linalg.norm(last[k][:3]) > np.linalg.norm(first[k][:3]) for k in common)
    assert grown > len(common) // 2


# -- rebuild criterion -----------------------------------------------------------------------
def lattice_sim(v_mover=0.0):
    """27 spheres on a 3 mm lattice (1 mm gaps, no contacts); the first may move along +x."""
    sim = Simulation("si", quiet=True)
    sim.create_box((0, 0, 0), (0.012, 0.012, 0.012), ntypes=1, boundary=("f", "f", "f"))
    x = [np.array(p) * 3e-3 + 1.5e-3 for p in itertools.product(range(3), repeat=3)]
    v = np.zeros((27, 3))
    v[0, 1] = -v_mover                            # towards the box edge: nothing to hit
    sim.add_particles(np.asarray(x), radius=1e-3, density=2500.0, v=v)
    materials(sim)
    sim.set_neighbor(SKIN)
    sim.set_pair_model(MODEL)
    sim.add_fix(NVESphere("nve"))
    sim.dt = 1e-4
    return sim


def test_static_configuration_never_rebuilds():
    sim = lattice_sim()
    sim.run(0)
    builds = sim.neighbor.builds
    sim.run(100)
    assert sim.neighbor.builds == builds         # nothing moved: the run resumes, no rebuild
    assert np.all(sim.extract("f") == 0.0)


def test_moving_beyond_half_the_skin_rebuilds_exactly_once():
    """LAMMPS' schedule (``relative_check`` off): a rebuild when one particle moved skin/2."""
    v, dt = 0.101, 1e-4
    sim = lattice_sim(v_mover=v)
    sim.neighbor.relative_check = False
    # first step after which the displacement k v dt exceeds skin/2 (here 50: 5.05e-4 > 5e-4)
    k_first = int(np.floor(0.5 * SKIN / (v * dt))) + 1
    sim.run(0)
    spy = BuildSpy(sim)
    builds = sim.neighbor.builds
    sim.run(k_first - 1)                         # 4.95e-4 moved: not yet
    assert sim.neighbor.builds == builds         # (and the set-up resumes: no build either)
    spy.steps.clear()
    sim.run(k_first + k_first // 2)              # crosses skin/2 twice, counted from step 0
    assert sim.neighbor.builds == builds + 2
    # builds in step k_first and k_first steps later (the counter is bumped after the build)
    assert spy.steps == [k_first - 1, 2 * k_first - 1]
    # the moving particle stayed clear of the others: no contact was ever made
    assert not np.any(sim.neighbor.hist[:, ACTIVE])


def test_one_particle_moving_past_resting_ones_rebuilds_after_a_whole_skin():
    """With the relative bound (the default) a particle moving among resting ones closes in on
    them by its own displacement only: the first rebuild comes once that exceeds the skin."""
    v, dt = 0.101, 1e-4
    sim = lattice_sim(v_mover=v)
    k_first = int(np.floor(SKIN / (v * dt))) + 1           # 99: 1.0e-3 > skin
    sim.run(0)
    spy = BuildSpy(sim)
    builds = sim.neighbor.builds
    sim.run(k_first - 1)
    assert sim.neighbor.builds == builds
    sim.run(1)
    assert sim.neighbor.builds == builds + 1 and spy.steps == [k_first - 1]
