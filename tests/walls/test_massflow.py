"""``fix massflow/mesh``: particles and mass crossing a mesh, against numpy bookkeeping.

A horizontal square mesh z = 0, |x|, |y| <= H, is only counted through (no wall acts on it);
particles fall under gravity without touching each other. The expected crossings come from the
trajectories: the start and end heights and, for particles moving sideways, the ballistic
crossing point x0 + vx t*, with t* from z0 − g t²/2 = 0. The starting grid keeps every
crossing point at least 1 mm from the square's edges, much more than the integrator's
position error (≈ g t dt ≈ 1e-4 m here), so the expected set is unambiguous: counts are exact
and masses agree to summation rounding (1e-12 relative).
"""
from __future__ import annotations

import numpy as np
import pytest

from helpers import RHO, make_sim

import jkrdem
from jkrdem.core.errors import InputError
from jkrdem.io.stl import write_stl
from jkrdem.walls import shapes
from jkrdem.walls.massflow import MassflowMesh
from jkrdem.walls.mesh import MeshSurface, TriangleMesh

H = 0.01
G = 9.81
DT = 1e-4


def square(z=0.0, n=3):
    return shapes.rectangle((-H, -H, z), (2 * H, 0, 0), (0, 2 * H, 0), n, n, alternate=True)


def falling_sim(x, v=None, tris=None, gravity=True):
    sim = make_sim("model hertz", gamma=None, lo=(-0.05, -0.05, -0.3), hi=(0.05, 0.05, 0.1))
    mesh = sim.add_fix(MeshSurface("m", TriangleMesh(square() if tris is None else tris, 1)))
    sim.add_fix(jkrdem.NVESphere("nve"))
    if gravity:
        sim.add_fix(jkrdem.Gravity("g", G, (0, 0, -1)))
    r = np.random.default_rng(2).uniform(4e-4, 8e-4, len(x))
    sim.add_particles(x, radius=r, density=RHO, v=v)
    sim.dt = DT
    return sim, mesh


def grid_stream():
    """Centres on a grid in x, y (every value ≥ 1 mm from ±H), heights spread above and below."""
    gx, gy = np.meshgrid(np.linspace(-0.0195, 0.0195, 14), np.linspace(-0.0185, 0.0185, 8))
    n = gx.size
    z = np.random.default_rng(7).uniform(-0.004, 0.04, n)
    return np.column_stack([gx.ravel(), gy.ravel(), z])


def by_id(sim, name):
    return sim.state.by_id(name)


def test_count_and_mass_equal_the_particles_through_the_square():
    x0 = grid_stream()
    sim, mesh = falling_sim(x0)
    fix = sim.add_fix(MassflowMesh("mf", mesh, vec_side=(0, 0, -1)))
    sim.run(900)                                  # 0.09 s: falls up to 40 mm
    z1 = by_id(sim, "x")[:, 2]
    inside = np.all(np.abs(x0[:, :2]) <= H, axis=1)
    went_down = (x0[:, 2] > 0) & (z1 <= 0)
    expected = went_down & inside
    assert 10 < expected.sum() and (went_down & ~inside).sum() > 10   # both kinds occur
    assert fix.count == expected.sum()
    assert fix.mass == pytest.approx(by_id(sim, "mass")[expected].sum(), rel=1e-12)
    vec = fix.compute_vector(sim)
    assert vec[0] == fix.mass and vec[1] == fix.count and vec[4] == vec[5] == 0.0


def test_delete_atoms_removes_exactly_the_particles_that_crossed():
    """An outlet: what crossed the square is deleted at once (f_ID[5], [6] equal [1], [2]);
    the others, beside the square or above it, fall on; ids are kept, as LIGGGHTS."""
    x0 = grid_stream()
    sim, mesh = falling_sim(x0)
    ids0 = sim.extract("id")
    fix = sim.add_fix(MassflowMesh("mf", mesh, vec_side=(0, 0, -1), delete_atoms=True))
    sim.run(450)
    sim.run(450)                                  # the list and the outputs go on after it
    inside = np.all(np.abs(x0[:, :2]) <= H, axis=1)
    kept = sim.extract("id")
    crossed = np.setdiff1d(ids0, kept)
    vec = fix.compute_vector(sim)
    assert crossed.size == fix.count == vec[5] > 10 and vec[4] == vec[0]
    assert np.all(inside[crossed - 1])            # ids are the rows of x0 plus one
    z1 = sim.extract("x")[:, 2]
    from_above = inside[kept - 1] & (x0[kept - 1, 2] > 0)
    assert np.all(z1[from_above] > 0)             # none that came down through it is left


def test_sideways_crossing_point_decides():
    """Particles start beside the square and drift into its footprint (or out of it) before
    they reach the plane: the crossing point, not the start or the end, decides."""
    x_cross = np.array([-0.018, -0.015, -0.012, -0.0085, -0.005, -0.002, 0.001, 0.004,
                        0.007, 0.0085, 0.0115, 0.014, 0.017, -0.0115])    # >= 1.5 mm from ±H
    z0 = 0.015 + 0.002 * np.arange(14)            # 2 mm apart in z: their paths never meet
    vx = np.where(np.arange(14) % 2 == 0, 0.2, -0.2)
    t_cross = np.sqrt(2 * z0 / G)
    x0 = np.column_stack([x_cross - vx * t_cross, np.zeros(14), z0])
    sim, mesh = falling_sim(x0, v=np.column_stack([vx, 0 * vx, 0 * vx]))
    fix = sim.add_fix(MassflowMesh("mf", mesh, vec_side=(0, 0, -1)))
    sim.run(1000)
    expected = np.abs(x_cross) <= H
    started_inside = np.abs(x0[:, 0]) <= H
    assert np.any(expected & ~started_inside) and np.any(~expected & started_inside)
    assert np.all(by_id(sim, "x")[:, 2] < 0)
    assert fix.count == expected.sum()
    assert fix.mass == pytest.approx(by_id(sim, "mass")[expected].sum(), rel=1e-12)


def test_count_once_and_multiple_with_a_particle_sent_back_up():
    """One particle falls through, is sent back up through the square, and falls again:
    ``count multiple`` counts 2 crossings (the upward one is against vec_side, not counted),
    ``count once`` 1. A second particle stays above: never counted."""
    sim, mesh = falling_sim([[0.001, 0.002, 0.005], [0.004, 0.0, 0.08]], gravity=False)
    sim.state.v[0] = (0, 0, -0.5)
    many = sim.add_fix(MassflowMesh("many", mesh, vec_side=(0, 0, -1)))
    once = sim.add_fix(MassflowMesh("one", mesh, vec_side=(0, 0, -1), once=True))
    sim.run(200)                                  # down to z = -0.005
    assert (many.count, once.count) == (1, 1)
    sim.set_velocity([0], (0, 0, 0.5))
    sim.run(200)                                  # back up to z = 0.005
    assert (many.count, once.count) == (1, 1)
    sim.set_velocity([0], (0, 0, -0.5))
    sim.run(200)
    assert (many.count, once.count) == (2, 1)
    m = float(sim.state.mass[sim.state.index_of([1])[0]])
    assert many.mass == pytest.approx(2 * m, rel=1e-14) and once.mass == pytest.approx(m)


def test_vec_side_up_counts_the_other_direction():
    sim, mesh = falling_sim([[0.001, 0.002, 0.005]], gravity=False, v=[[0, 0, -0.5]])
    up = sim.add_fix(MassflowMesh("up", mesh, vec_side=(0.3, 0, 1)))   # not normal: allowed
    sim.run(200)
    assert up.count == 0
    sim.set_velocity([0], (0, 0, 0.5))
    sim.run(200)
    assert up.count == 1


def test_rate_is_mass_over_time_since_the_last_read():
    x0 = grid_stream()
    sim, mesh = falling_sim(x0)
    fix = sim.add_fix(MassflowMesh("mf", mesh, vec_side=(0, 0, -1)))
    assert np.all(fix.compute_vector(sim)[2:4] == 0.0)     # no time has passed yet
    sim.run(500)
    first = fix.compute_vector(sim)
    assert first[2] == pytest.approx(first[0] / (500 * DT), rel=1e-12)
    assert first[3] == pytest.approx(first[1] / (500 * DT), rel=1e-12)
    assert np.array_equal(fix.compute_vector(sim), first)  # a second read at one step agrees
    sim.run(400)
    second = fix.compute_vector(sim)
    assert second[0] > first[0]
    assert second[2] == pytest.approx((second[0] - first[0]) / (400 * DT), rel=1e-12)


def test_point_at_outlet_counts_radially_inward_through_a_cylinder():
    """A cylinder wall (radius 10 mm, z in [0, 20] mm, point on the axis): particles moving
    toward the axis through the wall count, also where they pass the edge between two rows of
    triangles (z = 10 mm); ones passing above its rim do not; with ``inside_out`` only outward
    crossings count."""
    tris = shapes.cylinder(0.01, 0.0, 0.02, 24, 2)
    ang = np.linspace(0, 2 * np.pi, 12, endpoint=False) + 0.1
    zs = np.where(np.arange(12) % 3 == 0, 0.0202, 0.01)     # every third grazes the rim
    x0 = np.column_stack([0.014 * np.cos(ang), 0.014 * np.sin(ang), zs])
    v = -0.5 * np.column_stack([np.cos(ang), np.sin(ang), 0 * ang])
    sim, mesh = falling_sim(x0, v=v, tris=tris, gravity=False)
    toward = sim.add_fix(MassflowMesh("in", mesh, once=True, point_at_outlet=(0, 0, 0.01)))
    away = sim.add_fix(MassflowMesh("out", mesh, once=True, point_at_outlet=(0, 0, 0.01),
                                    inside_out=True))
    sim.run(160)                                  # 8 mm inward: through the wall at 10 mm
    assert toward.count == 8 and away.count == 0
    sim.state.v[sim.state.index_of(np.arange(1, 13))] = -v
    sim.run(160)
    assert toward.count == 8 and away.count == 8


def test_restart_continues_the_counts(tmp_path):
    """Run 2N equals run N, write_restart, read_restart, declare again, run N: the per-atom
    side markers and the totals survive."""
    stl = tmp_path / "sq.stl"
    write_stl(stl, square())
    x0 = grid_stream()

    def script(sim):
        sim.commands_string(f"""
            fix m all mesh/surface file {stl} type 1
            fix mf all massflow/mesh mesh m vec_side 0 0 -1 count once
            fix nve all nve/sphere
            fix g all gravity 9.81 vector 0 0 -1
        """)

    def fresh():
        sim, _ = falling_sim(x0)
        for k in ("m", "nve", "g"):
            sim.unfix(k)
        script(sim)
        return sim

    straight = fresh()
    straight.run(900)
    expected = straight.fixes["mf"].compute_vector(straight)[:2]

    half = fresh()
    half.run(450)
    half.command(f"write_restart {tmp_path / 'mf.restart'}")
    again = jkrdem.Simulation(quiet=True)
    again.command(f"read_restart {tmp_path / 'mf.restart'}")
    script(again)
    again.run(450)
    assert np.array_equal(again.fixes["mf"].compute_vector(again)[:2], expected)
    assert expected[1] > 10


def test_script_thermo_and_file(tmp_path):
    stl = tmp_path / "sq.stl"
    write_stl(stl, square())
    sim, _ = falling_sim(grid_stream())
    sim.unfix("m")
    out = tmp_path / "crossed.txt"
    sim.commands_string(f"""
        fix m all mesh/surface file {stl} type 1
        fix mf all massflow/mesh mesh m vec_side 0 0 -1 count once file {out} writeTime
        thermo_style custom step atoms f_mf[1] f_mf[2] f_mf[3]
        thermo 300
        run 900
        variable n equal f_mf[2]
    """)
    n = sim.extract_variable("n")
    rows = np.loadtxt(out, ndmin=2)
    assert n > 10 and rows.shape == (n, 9)            # id time diameter x y z vx vy vz
    assert open(out).readline().startswith("# ID time diameter")
    assert np.all(np.abs(rows[:, 3:5]) <= H + 2e-4) and np.all(rows[:, 5] <= 0)
    assert np.unique(rows[:, 0]).size == n


def test_file_is_confined(tmp_path):
    from jkrdem.io.confine import WritePolicy
    stl = tmp_path / "sq.stl"
    write_stl(stl, square())
    sim = jkrdem.Simulation(quiet=True)
    sim.write_policy = WritePolicy([tmp_path / "ok"])
    sim.commands_string(f"""
        region w block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
        create_box 1 w
        fix m all mesh/surface file {stl} type 1
    """)
    with pytest.raises(InputError, match="outside the folders"):
        sim.command(f"fix mf all massflow/mesh mesh m vec_side 0 0 -1 file {tmp_path / 'x.txt'}")


@pytest.mark.parametrize("args, message", [
    ("mesh m vec_side 0 0 -1 cuont once", "did you mean count"),
    ("mesh m vec_side 0 0 -1 delete_atoms maybe", "unknown massflow/mesh delete_atoms"),
    ("mesh m vec_side 1 0 0", "lies in the mesh plane"),
    ("mesh m vec_side 0 0 0", "nonzero vector"),
    ("mesh m point_at_outlet 0 0 0", "needs 'count once'"),
    ("mesh m vec_side 0 0 -1 inside_out", "only with 'point_at_outlet'"),
    ("vec_side 0 0 -1", "needs 'mesh MESH_ID'"),
    ("mesh nope vec_side 0 0 -1", "unknown mesh for massflow/mesh"),
    ("mesh m vec_side 0 0", "needs three numbers"),
    ("mesh m count sometimes vec_side 0 0 -1", "unknown massflow/mesh count"),
    ("mesh bent vec_side 0 0 -1", "is not planar"),
])
def test_bad_arguments(tmp_path, args, message):
    write_stl(tmp_path / "sq.stl", square())
    write_stl(tmp_path / "bent.stl", shapes.box((0, 0, 0), (0.01, 0.01, 0.01), open_top=True))
    sim = jkrdem.Simulation(quiet=True)
    sim.commands_string(f"""
        region w block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
        create_box 1 w
        fix m all mesh/surface file {tmp_path / 'sq.stl'} type 1
        fix bent all mesh/surface file {tmp_path / 'bent.stl'} type 1
    """)
    with pytest.raises(InputError, match=message):
        sim.command(f"fix mf all massflow/mesh {args}")
