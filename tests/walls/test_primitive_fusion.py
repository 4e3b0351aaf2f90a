"""Primitive walls of one model are computed in one pass (one kernel launch per model): the
forces are those of one kernel per wall, bit for bit, and walls of other models stay apart."""
import numpy as np

import jkrdem
from helpers import make_sim

MODEL = "model jkr/general tangential history"


def _box(split: bool, other_model_between: bool = False):
    """Spheres pressed into all five walls of an open box (a wall of another model too)."""
    sim = make_sim(MODEL, lo=(0, 0, 0), hi=(0.01, 0.01, 0.02), boundary=("f", "f", "f"))
    rng = np.random.default_rng(4)
    x = rng.uniform(0.0009, 0.0091, (150, 3)) * np.array([1, 1, 1.5])
    x[:10, 0] = 0.0009                   # overlapping the x walls, the floor and the cylinder
    x[10:20, 0] = 0.0091
    x[20:30, 1] = 0.0009
    x[30:40, 2] = 0.0009
    sim.add_particles(x, radius=1e-3, density=2500.0, v=rng.normal(0, 0.01, x.shape))
    walls = [jkrdem.PlaneWall("x0", MODEL, "xplane", 0.0, 1),
             jkrdem.PlaneWall("x1", MODEL, "xplane", 0.01, 1),
             jkrdem.PlaneWall("y0", MODEL, "yplane", 0.0, 1),
             jkrdem.CylinderWall("c", MODEL, "zcylinder", 0.0049, 0.005, 0.005, 1),
             jkrdem.PlaneWall("z0", MODEL, "zplane", 0.0, 1)]
    hertz = jkrdem.PlaneWall("y1", "model hertz tangential history", "yplane", 0.01, 1)
    walls.insert(3 if other_model_between else 5, hertz)
    for w in walls:
        sim.add_fix(w)
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.dt = 1e-7
    if split:      # every wall on its own, as before the walls were fused
        import jkrdem.simulation as S
        original = S.fuse_primitive_walls
        S.fuse_primitive_walls = lambda fixes: None
        try:
            sim.run(20)
        finally:
            S.fuse_primitive_walls = original
    else:
        sim.run(20)
    return sim, walls


def test_fused_walls_equal_one_kernel_per_wall():
    fused, walls = _box(False)
    assert [len(w._walls) for w in walls] == [5, 0, 0, 0, 0, 1]   # jkr group, hertz alone
    single, _ = _box(True)
    for name in ("f", "torque", "x", "v", "omega"):
        assert np.array_equal(fused.extract(name), single.extract(name)), name
    touching = np.abs(fused.extract("f")).max(axis=1) > 0
    assert touching.sum() > 40


def test_a_wall_of_another_model_in_between_changes_only_the_summation_order():
    fused, walls = _box(False, other_model_between=True)
    assert [len(w._walls) for w in walls] == [5, 0, 0, 1, 0, 0]
    single, _ = _box(True, other_model_between=True)
    f, g = fused.extract("f"), single.extract("f")
    assert np.abs(f - g).max() <= 1e-12 * np.abs(g).max()
