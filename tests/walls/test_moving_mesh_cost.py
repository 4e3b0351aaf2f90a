"""Moving meshes without per-step Python work that scales with the triangle count.

1. The Python lines executed per step (counted with sys.settrace, as tests/test_step_loop.py
   does) are the same for a turning, stress-tracking drum of 840 and of 7840 triangles, both on
   the path that rebuilds every list every step and on the path that rebuilds nothing; and on
   the latter the temporaries of a step (tracemalloc peak: numpy's and the compiled kernels'
   arrays) do not grow with the triangles either.
2. The compiled motion step is the motion: a turning mesh after N steps is the rotation of its
   initial vertices by N ω dt (to 1e-12 of the mesh size: N steps of rounding, ~N·1e-16), its
   normals, centroids and areas are those of the rotated triangles, and the wall sees the
   rotation's velocity field; a wiggle is the closed form x0 + A sin ωt; linear then rotate is
   the step-by-step composition in declared order (numpy reference).
3. A wall over several meshes (gathered arrays, updated in place) gives the same forces on the
   particles and the same per-triangle loads, bit for bit, as one mesh of the same triangles.
"""
from __future__ import annotations

import math
import sys
import tracemalloc

import numpy as np

from helpers import RHO, make_sim

import jkrdem
from jkrdem.walls import shapes
from jkrdem.walls.mesh import MeshSurface, TriangleMesh, rotation_matrix
from jkrdem.walls.mesh_wall import MeshWall
from jkrdem.walls.motion import MoveMesh

R_DRUM = 0.05
MODEL = "model jkr/general tangential history"


def _drum_sim(n_around, n_along, n_radial, period=0.5):
    sim = make_sim(MODEL, lo=(-0.06, -0.02, -0.06), hi=(0.06, 0.02, 0.06), skin=5e-4)
    tris = shapes.drum(R_DRUM, -0.01, 0.01, n_around, n_along, axis="y", n_radial=n_radial)
    mesh = TriangleMesh(tris, 1)
    sim.add_fix(MeshSurface("drum", mesh, stress=True))
    sim.add_fix(MeshWall("w", MODEL, ["drum"]))
    sim.add_fix(MoveMesh("spin", "drum", mesh, "rotate", origin=(0, 0, 0), axis=(0, 1, 0),
                         period=period))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81, (0, 0, -1)))
    # a layer resting on the bottom of the drum (touching it) and one above
    r = 2e-3
    pts = [(x, y, -math.sqrt(R_DRUM ** 2 - x * x) + r - 1e-6 + dz)
           for x in np.arange(-0.02, 0.0201, 4.4e-3) for y in (-0.005, 0.0, 0.005)
           for dz in (0.0, 0.006)]
    sim.add_particles(pts, radius=r, density=RHO)
    sim.dt = 1e-6
    return sim, mesh


def _lines_per_step(n_around, n_along, n_radial, rebuild_every_step):
    sim, mesh = _drum_sim(n_around, n_along, n_radial, period=0.5 if rebuild_every_step else 1e4)
    sim.run(0)
    sim.neighbor.check = not rebuild_every_step
    for _ in range(2):              # first calls may load kernels from the cache (Python code)
        sim.advance()
    wall = sim.fixes["w"]
    builds = (sim.neighbor.builds, wall._built_for)
    count = 0

    def tracer(frame, event, arg):
        nonlocal count
        if event == "line":
            count += 1
        return tracer

    sys.settrace(tracer)
    try:
        for _ in range(5):
            sim.advance()
    finally:
        sys.settrace(None)
    rebuilt = (sim.neighbor.builds, wall._built_for) != builds
    assert rebuilt == rebuild_every_step
    assert wall.contact_count() > 0
    # numpy temporaries: the peak of the memory numpy allocates during a step (numpy reports
    # its data buffers to tracemalloc; arrays made inside compiled kernels are not seen)
    tracemalloc.start()
    try:
        peak = 0
        for _ in range(5):
            tracemalloc.reset_peak()
            base = tracemalloc.get_traced_memory()[0]
            sim.advance()
            peak = max(peak, tracemalloc.get_traced_memory()[1] - base)
    finally:
        tracemalloc.stop()
    return mesh.ntri, count / 5, peak


def test_python_work_per_step_is_independent_of_triangle_count():
    for rebuild in (True, False):
        n_small, small, peak_small = _lines_per_step(140, 2, 1, rebuild)
        n_large, large, peak_large = _lines_per_step(560, 4, 2, rebuild)
        assert (n_small, n_large) == (840, 7840)
        assert large == small, (rebuild, small, large)
        if not rebuild:     # (a candidate build makes its cell -> triangle lists, compiled)
            # one (ntri, 3) float array of the large mesh would be 188 kB
            assert peak_large - peak_small < 16_000, (peak_small, peak_large)


def _geometry_of(v):
    e = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    area2 = np.linalg.norm(e, axis=1)
    return 0.5 * area2, e / area2[:, None], v.mean(axis=1)


def test_turning_mesh_is_the_rotation_of_its_initial_vertices():
    """Axis (1, 2, 2)/3 through (0.01, −0.02, 0.005), 1000 steps: vertices, normals, centroids
    and areas against the rotation by N ω dt of the initial mesh; the wall's per-triangle
    velocity field v(p) = ω × (p − o) at the centroids, for a wall over the turning mesh and a
    resting conveyor mesh (gathered arrays)."""
    sim = make_sim(MODEL, lo=(-0.1, -0.1, -0.1), hi=(0.1, 0.1, 0.1))
    tris0 = shapes.drum(R_DRUM, -0.01, 0.01, 40, 2, axis="y")
    floor0 = shapes.rectangle((-0.05, -0.05, -0.08), (0.1, 0, 0), (0, 0.1, 0), 4, 4)
    turning, floor = TriangleMesh(tris0.copy(), 1), TriangleMesh(floor0.copy(), 1)
    floor.surface_velocity = np.array([0.1, 0.0, 0.0])
    sim.add_fix(MeshSurface("drum", turning, stress=True))
    sim.add_fix(MeshSurface("floor", floor))
    wall = sim.add_fix(MeshWall("w", MODEL, ["drum", "floor"]))
    origin, axis, period = np.array([0.01, -0.02, 0.005]), np.array([1.0, 2.0, 2.0]) / 3, 0.37
    sim.add_fix(MoveMesh("spin", "drum", turning, "rotate", origin=origin, axis=axis,
                         period=period))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_particles([(0.09, 0.09, 0.09)], radius=1e-3, density=RHO)   # out of the meshes' way
    sim.dt = 1e-4
    steps = 1000
    sim.run(steps)
    omega = 2 * math.pi / period
    rot = rotation_matrix(axis, omega * steps * sim.dt)
    expected = (tris0 - origin) @ rot.T + origin
    scale = np.abs(tris0).max()
    assert np.abs(turning.vertices - expected).max() < 1e-12 * scale
    areas, normals, centroids = _geometry_of(expected)
    assert np.abs(turning.areas - areas).max() < 1e-12 * areas.max()
    assert np.abs(turning.normals - normals).max() < 1e-12
    assert np.abs(turning.centroids - centroids).max() < 1e-12 * scale
    rotated_normals = _geometry_of(tris0)[1] @ rot.T
    assert np.abs(turning.normals - rotated_normals).max() < 1e-12
    assert np.array_equal(floor.vertices, floor0)          # the conveyor mesh stays put
    # what the contact kernel gets: gathered triangles and normals, per-triangle fields
    tris, tri_normals, vel_a, vel_w = wall._geometry()
    assert np.array_equal(tris, np.concatenate([turning.vertices, floor.vertices]))
    assert np.array_equal(tri_normals, np.concatenate([turning.normals, floor.normals]))
    c = np.concatenate([turning.centroids, floor.centroids])
    v_wall = vel_a + np.cross(vel_w, c)
    n = turning.ntri
    w = omega * axis
    v_expected = np.cross(w, turning.centroids - origin)
    assert np.abs(v_wall[:n] - v_expected).max() < 1e-12 * omega * scale
    assert np.abs(v_wall[n:] - [0.1, 0.0, 0.0]).max() < 1e-15
    assert np.allclose(turning.velocity_at(turning.centroids), v_expected, rtol=0,
                       atol=1e-12 * omega * scale)


def test_wiggle_is_the_closed_form_and_motions_compose_in_declared_order():
    sim = make_sim(MODEL)
    base = shapes.box((-0.02, -0.02, -0.02), (0.02, 0.02, 0.02), 2)
    wiggling, composed = TriangleMesh(base.copy(), 1), TriangleMesh(base.copy(), 1)
    sim.add_fix(MeshSurface("a", wiggling))
    sim.add_fix(MeshSurface("b", composed))
    sim.add_fix(MeshWall("w", MODEL, ["a", "b"]))
    amp, period = np.array([1e-3, -2e-3, 5e-4]), 0.013
    sim.add_fix(MoveMesh("wig", "a", wiggling, "wiggle", amplitude=amp, period=period))
    vel, origin, axis = np.array([0.3, 0.0, -0.1]), np.array([0.0, 0.01, 0.0]), (0, 0, 1)
    sim.add_fix(MoveMesh("lin", "b", composed, "linear", velocity=vel))
    sim.add_fix(MoveMesh("rot", "b", composed, "rotate", origin=origin, axis=axis, period=0.2))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_particles([(0.0, 0.0, 0.0)], radius=1e-3, density=RHO)
    sim.dt = 1e-5
    steps = 700
    sim.run(steps)
    omega = 2 * math.pi / period
    t = steps * sim.dt
    scale = np.abs(base).max()
    assert np.abs(wiggling.vertices - (base + amp * math.sin(omega * t))).max() < 1e-12 * scale
    a, w = wiggling.velocity_field()
    assert np.abs(a - amp * omega * math.cos(omega * t)).max() < 1e-12 * np.abs(amp).max() * omega
    assert not w.any()
    ref = base.copy()
    rot = rotation_matrix(axis, 2 * math.pi / 0.2 * sim.dt)
    for _ in range(steps):              # declared order: the translation first, then the turn
        ref = ref + vel * sim.dt
        ref = (ref - origin) @ rot.T + origin
    assert np.abs(composed.vertices - ref).max() < 1e-12 * np.abs(ref).max()
    assert np.abs(composed.normals - _geometry_of(ref)[1]).max() < 1e-12


def _floor_sim(meshes):
    sim = make_sim(MODEL, lo=(-0.03, -0.03, -0.01), hi=(0.03, 0.03, 0.03))
    ids = []
    for k, tris in enumerate(meshes):
        mesh = TriangleMesh(tris, 1)
        mesh.surface_velocity = np.array([0.05, 0.0, 0.0])
        sim.add_fix(MeshSurface(f"m{k}", mesh, stress=True, reference_point=(0.0, 0.0, -0.01)))
        ids.append(f"m{k}")
    sim.add_fix(MeshWall("w", MODEL, ids))
    sim.add_fix(MoveMesh("spin", "m0", sim.fixes["m0"].mesh, "rotate", origin=(0, 0, 0),
                         axis=(0, 0, 1), period=3.0))
    sim.add_fix(jkrdem.NVESphere("nve"))
    sim.add_fix(jkrdem.Gravity("g", 9.81, (0, 0, -1)))
    g = np.arange(-0.015, 0.0151, 3e-3)
    sim.add_particles([(x, y, 1e-3 - 2e-7) for x in g for y in g], radius=1e-3, density=RHO)
    sim.dt = 2e-6
    return sim


def test_wall_over_several_meshes_equals_one_mesh():
    left = shapes.rectangle((-0.02, -0.02, 0.0), (0.02, 0, 0), (0, 0.04, 0), 4, 8)
    right = shapes.rectangle((0.0, -0.02, 0.0), (0.02, 0, 0), (0, 0.04, 0), 4, 8)
    split = _floor_sim([np.concatenate([left, right])[:64], np.concatenate([left, right])[64:]])
    # both halves turn together in the split case: m0 turns, so give m1 the same motion
    m1 = split.fixes["m1"].mesh
    split.add_fix(MoveMesh("spin1", "m1", m1, "rotate", origin=(0, 0, 0), axis=(0, 0, 1),
                           period=3.0))
    whole = _floor_sim([np.concatenate([left, right])])
    for sim in (split, whole):
        sim.run(300)
    for k in ("x", "v", "omega", "f", "torque"):
        assert np.array_equal(split.extract(k), whole.extract(k)), k
    m0 = split.fixes["m0"].mesh
    one = whole.fixes["m0"].mesh
    assert np.array_equal(np.concatenate([m0.vertices, m1.vertices]), one.vertices)
    loads = np.concatenate([m0.triangle_force, m1.triangle_force])
    assert np.abs(loads).sum() > 0 and np.count_nonzero(m1.triangle_force[:, 2]) > 0
    assert np.array_equal(loads, one.triangle_force)
    assert np.array_equal(np.concatenate([m0.triangle_torque, m1.triangle_torque]),
                          one.triangle_torque)
    total = split.fixes["m0"].compute_vector(split) + split.fixes["m1"].compute_vector(split)
    assert np.allclose(total, whole.fixes["m0"].compute_vector(whole), rtol=1e-12, atol=0)
