"""Regions with LAMMPS's ``move v_x v_y v_z`` and ``rotate v_theta Px Py Pz Rx Ry Rz``.

The checks compare the engine with transformations written here independently (rotations from
unit quaternions, not the engine's Rodrigues matrix). Tolerances: membership is exact except
within 1e-9 of a face (points there are left out: rounding may put them on either side);
bounds agree to 1e-12 (a few roundings of O(1) numbers); sampled surfaces approach the exact
bounds from inside to within the sampling resolution (1e-3 of the radius here).
"""
from __future__ import annotations

import numpy as np
import pytest

import jkrdem
from jkrdem.core.errors import InputError
from jkrdem.core.region import Block, Cylinder, Sphere

from helpers import hertz_lines
from insert.insert_helpers import commands

DT = 1e-4


def quaternion_rotate(p, axis, angle):
    """p rotated by ``angle`` about unit ``axis`` through the origin: q p q*."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    w, v = np.cos(angle / 2), np.sin(angle / 2) * a
    t = 2.0 * np.cross(v, p)
    return p + w * t + np.cross(v, t)


def scripted(text: str) -> jkrdem.Simulation:
    sim = jkrdem.Simulation(quiet=True)
    commands(sim, """
        units si
        region world block -1 1 -1 1 -1 1 units box
        create_box 1 world
    """ + text)
    return sim


MOTION = """
    variable dx equal 0.01*step
    variable dz equal -0.002*step
    variable th equal 0.03*step
"""
P, AX = np.array([0.1, -0.2, 0.05]), np.array([1.0, 2.0, 2.0])


def local_of(x, step):
    """Inverse of: rotate by 0.03 step about AX through P, then move by (0.01, 0, -0.002) step."""
    d = np.array([0.01, 0.0, -0.002]) * step
    return np.array([quaternion_rotate(q - d - P, AX, -0.03 * step) + P for q in x])


@pytest.mark.parametrize("shape, inside", [
    ("block -0.2 0.3 -0.1 0.25 0.0 0.4",
     lambda q: np.all((q >= [-0.2, -0.1, 0.0]) & (q <= [0.3, 0.25, 0.4]), axis=1)),
    ("cylinder y 0.1 0.05 0.2 -0.3 0.2",
     lambda q: ((q[:, 0] - 0.1) ** 2 + (q[:, 2] - 0.05) ** 2 <= 0.04)
     & (q[:, 1] >= -0.3) & (q[:, 1] <= 0.2)),
    ("sphere 0.05 0.1 -0.05 0.3",
     lambda q: np.sum((q - [0.05, 0.1, -0.05]) ** 2, axis=1) <= 0.09),
])
def test_contains_equals_transformed_membership(shape, inside):
    sim = scripted(MOTION + f"region r {shape} units box move v_dx NULL v_dz "
                   f"rotate v_th {' '.join(map(str, P))} {' '.join(map(str, AX))}")
    region = sim.regions["r"]
    x = np.random.default_rng(3).uniform(-0.8, 0.8, (4000, 3))
    for step in (0, 7, 25, 60):
        sim.step = step
        q = local_of(x, step)
        expected = inside(q)
        # the same test 1e-9 inside and outside: points that close to a face are left out
        near = inside(q * (1 + 1e-9)) != inside(q * (1 - 1e-9))
        got = region.contains(x)
        assert np.array_equal(got[~near], expected[~near]), step
        assert 20 < expected.sum() < 3980        # both answers occur


def test_moving_static_styles_read_as_moved():
    """A moving block/cylinder/sphere is still an instance of its style; its coordinates are
    those of the moved region (what insertion reads), once per step."""
    sim = scripted(MOTION + """
        region b block 0 0.1 0 0.2 0 0.3 units box move v_dx NULL v_dz
        region c cylinder z 0.1 0.2 0.05 0 0.3 units box move v_dx v_dx NULL
        region s sphere 0 0 0 0.1 units box rotate v_th 0.1 0 0 0 0 1
    """)
    b, c, s = (sim.regions[k] for k in "bcs")
    assert isinstance(b, Block) and isinstance(c, Cylinder) and isinstance(s, Sphere)
    sim.step = 40
    assert np.allclose(b.lo, [0.4, 0.0, -0.08], atol=1e-15)
    assert np.allclose(b.hi, [0.5, 0.2, 0.22], atol=1e-15)
    assert (c.c1, c.c2, c.lo, c.hi) == pytest.approx((0.5, 0.6, 0.0, 0.3), abs=1e-15)
    # the sphere's centre turns 1.2 rad about the z axis through (0.1, 0, 0)
    expected = quaternion_rotate(np.array([-0.1, 0, 0]), (0, 0, 1), 1.2) + [0.1, 0, 0]
    assert np.allclose(s.center, expected, atol=1e-14)
    lo, hi = s.bounds()
    assert np.allclose(lo, expected - 0.1, atol=1e-14) and np.allclose(hi, expected + 0.1)


def test_rotated_block_and_cylinder_extent():
    sim = scripted("""
        variable q equal PI/2
        variable t equal 0.7
        region b block 0 0.4 0 0.1 0 0.2 units box rotate v_q 0 0 0 0 0 1
        region c cylinder z 0 0 0.1 0 0.5 units box rotate v_t 0 0 0 1 1 0
        region d block -0.1 0.3 0 0.2 0.1 0.25 units box rotate v_t 0.05 0.02 0 1 -2 0.5
    """)
    # a quarter turn about z maps x in [0, 0.4] to y in [0, 0.4], y in [0, 0.1] to x in [-0.1, 0]
    lo, hi = sim.regions["b"].bounds()
    assert np.allclose(lo, [-0.1, 0.0, 0.0], atol=1e-12)
    assert np.allclose(hi, [0.0, 0.4, 0.2], atol=1e-12)
    # general block: the extent of its eight corners turned independently
    corners = np.array([[x, y, z] for x in (-0.1, 0.3) for y in (0, 0.2) for z in (0.1, 0.25)])
    turned = np.array([quaternion_rotate(p - [0.05, 0.02, 0], (1, -2, 0.5), 0.7) + [0.05, 0.02, 0]
                       for p in corners])
    lo, hi = sim.regions["d"].bounds()
    assert np.allclose(lo, turned.min(axis=0), atol=1e-12)
    assert np.allclose(hi, turned.max(axis=0), atol=1e-12)
    # cylinder: densely sampled rims of both end discs reach the bounds from inside
    phi = np.linspace(0, 2 * np.pi, 20001)
    rim = np.concatenate([np.column_stack([0.1 * np.cos(phi), 0.1 * np.sin(phi),
                                           np.full_like(phi, z)]) for z in (0.0, 0.5)])
    turned = np.array([quaternion_rotate(p, (1, 1, 0), 0.7) for p in rim])
    lo, hi = sim.regions["c"].bounds()
    assert np.all(lo <= turned.min(axis=0) + 1e-12) and np.all(hi >= turned.max(axis=0) - 1e-12)
    assert np.allclose(lo, turned.min(axis=0), atol=1e-4 * 0.1)
    assert np.allclose(hi, turned.max(axis=0), atol=1e-4 * 0.1)


def test_group_region_uses_the_region_where_it_is_then():
    """``group ID region R`` is static (as LAMMPS): evaluated once, at the command's step."""
    sim = scripted("""
        variable dx equal 0.01*step
        region r block -0.1 0.1 -0.5 0.5 -0.5 0.5 units box move v_dx NULL NULL
    """)
    xs = np.linspace(-0.5, 0.5, 21) + 0.001
    sim.add_particles(np.column_stack([xs, 0 * xs, 0 * xs]), radius=0.001, density=1000.0)
    sim.step = 30                     # the block now spans x in [0.2, 0.4]
    sim.command("group g region r")
    x = sim.state.x[sim.group_rows("g"), 0]
    assert np.array_equal(np.sort(x), xs[(xs >= 0.2) & (xs <= 0.4)])


def _insertion_sim():
    sim = jkrdem.Simulation(quiet=True)
    commands(sim, """
        units si
        boundary p p f
        region world block 0 0.2 0 0.02 0 0.02 units box
        create_box 1 world
    """ + hertz_lines() + """
        timestep 1e-5
        variable vx equal 5.0
        variable dx equal v_vx*time
        region feed block 0.002 0.012 0.002 0.018 0.002 0.018 units box move v_dx NULL NULL
        fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0005
        fix pdd all particledistribution/discrete 15485867 1 pts 1.0
        fix ins all insert/pack seed 32452843 distributiontemplate pdd insert_every 100 overlapcheck yes all_in yes vel constant 0 0 0 particles_in_region 10 region feed
    """)
    return sim


def test_insert_pack_follows_a_region_moving_at_constant_velocity():
    """The region moves 5 m/s x 1e-3 s = 5 mm (half its width) between insertions; every
    particle inserted lies inside the region as it is at its insertion step (no gravity, no
    integrator: particles stay where they were put), and none where the region was at the
    start. ``all_in`` keeps the centres r = 0.5 mm from the faces, more than the region moves
    in one step (50 µm), so the check holds whether the step is counted before or after."""
    sim = _insertion_sim()
    region = sim.regions["feed"]
    start_lo, start_hi = region.bounds()
    seen = 0
    for k in range(6):
        sim.run(100)
        step = 100 * k + 1                       # insertions at steps 1, 101, ...
        s = sim.state
        new = s.id > seen
        assert 0 < new.sum() <= 10
        x = s.x[new]
        for at in (step - 1, step):
            lo = np.array([0.002, 0.002, 0.002]) + [5.0 * at * 1e-5, 0, 0]
            hi = np.array([0.012, 0.018, 0.018]) + [5.0 * at * 1e-5, 0, 0]
            assert np.all((x >= lo) & (x <= hi)), (k, at)
        if k >= 2:                                # moved off its starting place by then
            assert not np.any(np.all((x >= start_lo) & (x <= start_hi), axis=1))
        seen = int(s.id.max())


def test_restart_reproduces_the_region_position(tmp_path):
    path = tmp_path / "r.restart"
    region_line = ("region r block 0.02 0.06 0.01 0.03 0.01 0.05 units box move v_dx NULL NULL "
                   "rotate v_th 0.04 0.02 0.03 0 0 1")
    motion = "variable dx equal 0.3*time\nvariable th equal 2.0*time"
    sim = _insertion_sim()
    commands(sim, motion + "\n" + region_line)
    sim.run(250)
    sim.command(f"write_restart {path}")
    before = sim.regions["r"].bounds()
    probe = np.random.default_rng(5).uniform(0, 0.2, (3000, 3)) * [1, 0.1, 0.1]
    inside = sim.regions["r"].contains(probe)

    again = jkrdem.Simulation(quiet=True)
    again.command(f"read_restart {path}")
    commands(again, motion + "\n" + region_line)
    assert again.step == 250
    after = again.regions["r"].bounds()
    assert np.array_equal(before[0], after[0]) and np.array_equal(before[1], after[1])
    assert np.array_equal(again.regions["r"].contains(probe), inside)
    assert 0 < inside.sum()


# -- errors --------------------------------------------------------------------------------
@pytest.mark.parametrize("line, message", [
    ("region r block 0 1 0 1 0 1 units box move v_a NULL", "expected at least 3 arguments"),
    ("region r block 0 1 0 1 0 1 units box move a NULL NULL", "needs an equal-style variable"),
    ("region r block 0 1 0 1 0 1 units box move NULL NULL NULL", "moves nothing"),
    ("region r block 0 1 0 1 0 1 units box rotate v_e 0 0 0 0 0 0", "nonzero vector"),
    ("region r block 0 1 0 1 0 1 units box rotate NULL 0 0 0 0 0 1", "equal-style variable"),
    ("region r block 0 1 0 1 0 1 units box open 1", "'open' is not supported"),
    ("region r block 0 1 0 1 0 1 units box mvoe v_e NULL NULL", "did you mean move"),
    ("region r sphere 0 0 0 1 units box move v_atomic NULL NULL", "is atom-style"),
])
def test_bad_motion_arguments(line, message):
    sim = scripted("variable e equal step\nvariable atomic atom x")
    with pytest.raises(InputError, match=message.replace("(", r"\(")):
        sim.command(line)


def test_variable_checked_at_first_use():
    sim = scripted("region r block 0 0.1 0 0.1 0 0.1 units box move v_later NULL NULL")
    with pytest.raises(InputError, match="undefined variable 'later'"):
        sim.regions["r"].contains(np.zeros((1, 3)))
    sim.command("variable later atom x")
    with pytest.raises(InputError, match="is atom-style"):
        sim.regions["r"].bounds()


def test_insertion_into_a_rotating_block_is_refused():
    sim = _insertion_sim()
    commands(sim, """
        variable th equal 0.1*step
        region rot block 0.02 0.06 0.005 0.015 0.005 0.015 units box rotate v_th 0.04 0.01 0.01 0 0 1
        unfix ins
        fix ins2 all insert/pack seed 32452843 distributiontemplate pdd insert_every once particles_in_region 5 region rot
    """)
    with pytest.raises(InputError, match="region rot rotates.*insertion into it is not supported"):
        sim.run(1)
