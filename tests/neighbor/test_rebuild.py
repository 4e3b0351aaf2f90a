"""When the neighbour list is rebuilt: LAMMPS' rule (some particle moved more than skin/2) or,
tighter and still safe, only when two particles may have closed in by more than the skin (the
box of all displacement vectors); the list always holds every pair within the cutoff."""
import numpy as np

import jkrdem
from jkrdem.neighbor.cells import displacement_check, must_rebuild
from .test_neighbor import SKIN, brute_force_pairs, listed_pairs, materials


def _cloud(v, seed=2):
    """343 spheres on a jittered lattice of 1.8 mm in a periodic box (none touching)."""
    rng = np.random.default_rng(seed)
    sim = jkrdem.Simulation("si", quiet=True)
    sim.create_box((0, 0, 0), (0.0126, 0.0126, 0.0126), ntypes=1, boundary=("p", "p", "p"))
    g = np.stack(np.meshgrid(*[np.arange(7)] * 3, indexing="ij"), -1).reshape(-1, 3)
    x = (g + 0.5) * 1.8e-3 + rng.uniform(-2e-4, 2e-4, g.shape)
    n = x.shape[0]
    sim.add_particles(x, radius=rng.uniform(0.4e-3, 0.6e-3, n), density=2500.0, v=v(x))
    materials(sim)
    sim.set_neighbor(SKIN)
    sim.set_pair_model("model hertz tangential history")
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-5
    return sim


def test_the_two_bounds():
    skin_sq = 1.0
    assert not must_rebuild(0.2, 0.0, skin_sq, True)        # |u| 0.45 < skin/2
    assert must_rebuild(0.3, 0.0, skin_sq, False)           # LAMMPS: |u| 0.55 > skin/2
    assert not must_rebuild(0.3, 0.5, skin_sq, True)        # but the spread is 0.71 < skin
    assert must_rebuild(0.3, 1.2, skin_sq, True)            # both bounds above the skin
    x_ref = np.zeros((4, 3))
    x = np.array([[0.6, 0, 0], [0.6, 0, 0], [0.6, 0.1, 0], [0.65, 0, 0.0]])   # moving as one
    assert displacement_check(x, x_ref, skin_sq, False)
    assert not displacement_check(x, x_ref, skin_sq, True)


def test_a_cloud_moving_as_one_is_not_rebuilt_and_its_list_stays_right():
    sim = _cloud(lambda x: np.tile([3.0, -1.0, 2.0], (x.shape[0], 1)))   # 0.04 mm per step
    sim.run(0)
    builds = sim.neighbor.builds
    sim.run(60)          # 2.2 mm: LAMMPS' rule would rebuild every 12 steps
    assert sim.neighbor.builds == builds
    s = sim.state
    moved = s.x - sim.neighbor.x_ref
    assert np.linalg.norm(moved, axis=1).min() > 2 * SKIN
    listed, _ = listed_pairs(sim)
    # the pairs within the cutoff now (positions wrapped as the build would)
    x = s.x % sim.box.length
    sure, _ = brute_force_pairs(x, s.radius, s.id, sim.box.length, np.ones(3, bool), 0.0)
    assert sure - listed == set()


def test_a_sheared_cloud_is_rebuilt_in_time():
    """Layers sliding past each other: relative motion, so the box of displacements grows and
    the list is rebuilt; at every step all touching pairs are listed."""
    sim = _cloud(lambda x: np.stack([400.0 * (x[:, 2] - 0.0063), 0 * x[:, 0], 0 * x[:, 0]], 1))
    sim.run(0)
    for _ in range(12):
        sim.run(10)
        s = sim.state
        listed, _ = listed_pairs(sim)
        x = s.x % sim.box.length
        sure, _ = brute_force_pairs(x, s.radius, s.id, sim.box.length, np.ones(3, bool), 0.0)
        assert sure - listed == set()
    assert sim.neighbor.builds > 3


def test_a_mesh_wall_keeps_lammps_rule():
    sim = _cloud(lambda x: np.tile([3.0, -1.0, 2.0], (x.shape[0], 1)))
    tri = np.array([[[0.0, 0.0, 0.0001], [0.0126, 0.0, 0.0001], [0.0, 0.0126, 0.0001]]])
    sim.add_fix(jkrdem.MeshSurface("m", jkrdem.TriangleMesh(tri, 1)))
    sim.add_fix(jkrdem.MeshWall("w", "model hertz tangential history", ["m"]))
    sim.run(0)
    builds = sim.neighbor.builds
    assert not sim.neighbor.relative
    sim.run(60)
    assert sim.neighbor.builds >= builds + 4
