"""Mesh generators: areas against the exact and the analytic values (with the tessellation
error bound derived below), inward normals, closed surfaces, transforms, and the example STL
files being what examples/geometry/make_stl.py makes.

Tessellation error. Corners lie on the exact surface (inscribed polygons), with x = π/n for n
facets around:
* cylinder side: A = 2 n r sin(x) L against 2 π r L: A/A_exact = sin(x)/x ≥ 1 - x²/6;
* cap (disc): A = (n/2) r² sin(2x) against π r²: ratio sin(2x)/(2x) ≥ 1 - 2x²/3;
* cone frustum: each facet is a planar trapezoid of parallel sides 2 r_b sin(x), 2 r_t sin(x)
  and height sqrt(H² + (Δr cos x)²), so A = n sin(x) (r_b + r_t) sqrt(H² + Δr² cos² x) against
  π (r_b + r_t) sqrt(H² + Δr²): ratio ≥ (1 - x²/6) cos x ≥ 1 - 2x²/3.
"""
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from jkrdem.io.stl import normals_and_areas, read_stl
from jkrdem.walls import shapes

REPO = Path(__file__).resolve().parents[2]


def area(tri):
    return normals_and_areas(tri)[1].sum()


def signed_volume(tri):
    """Divergence theorem: +V for a closed surface with outward normals, -V for inward."""
    return np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0


def edge_uses(tri):
    """How often each undirected edge occurs, and whether every directed edge occurs once
    (a closed, consistently oriented surface has every edge twice, once each way)."""
    keys = [tuple(np.round(np.concatenate([t[i], t[(i + 1) % 3]]), 12)) for t in tri
            for i in range(3)]
    undirected = {}
    for k in keys:
        u = min(k[:3], k[3:]), max(k[:3], k[3:])
        undirected[u] = undirected.get(u, 0) + 1
    return set(undirected.values()), len(set(keys)) == len(keys)


def test_rectangle_area_count_and_identical_normals():
    u, v = np.array([0.3, 0.1, 0.0]), np.array([-0.05, 0.2, 0.15])
    for alternate in (False, True):
        tri = shapes.rectangle((1.0, 2.0, 3.0), u, v, 7, 5, alternate=alternate)
        n, a = normals_and_areas(tri)
        assert tri.shape == (2 * 7 * 5, 3, 3)
        exact = np.linalg.norm(np.cross(u, v))
        assert area(tri) == pytest.approx(exact, rel=1e-13)
        want = np.cross(u, v) / exact
        print(f"rectangle alternate={alternate}: area error {area(tri) / exact - 1:.2e}, "
              f"normal spread {np.abs(n - want).max():.2e}")
        assert np.abs(n - want).max() < 1e-14
        assert np.allclose(a, exact / 70, rtol=1e-12)
    plain = shapes.rectangle((0, 0, 0), (1, 0, 0), (0, 1, 0), 2, 2)
    alt = shapes.rectangle((0, 0, 0), (1, 0, 0), (0, 1, 0), 2, 2, alternate=True)
    assert not np.array_equal(plain, alt)      # the diagonals differ on the odd cells


@pytest.mark.parametrize("open_top", [False, True])
def test_box_area_inward_normals_closed(open_top):
    lo, hi = np.array([-0.1, 0.0, 0.2]), np.array([0.3, 0.05, 0.5])
    L = hi - lo
    tri = shapes.box(lo, hi, (4, 2, 3), open_top=open_top)
    exact = 2 * (L[0] * L[1] + L[1] * L[2] + L[2] * L[0]) - (L[0] * L[1] if open_top else 0)
    assert area(tri) == pytest.approx(exact, rel=1e-13)
    n, _ = normals_and_areas(tri)
    inward = np.einsum("ij,ij->i", n, (lo + hi) / 2 - tri.mean(axis=1))
    assert np.all(inward > 0)
    assert np.all(np.abs(n).max(axis=1) == 1.0)       # axis-aligned faces
    if open_top:
        assert not np.any(np.all(tri[:, :, 2] == hi[2], axis=1))
    else:
        uses, consistent = edge_uses(tri)
        assert uses == {2} and consistent
        assert signed_volume(tri) == pytest.approx(-np.prod(L), rel=1e-12)


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_cylinder_area_and_normals_point_to_the_axis(axis):
    r, z0, z1, n = 0.02, -0.01, 0.07, 48
    tri = shapes.cylinder(r, z0, z1, n, 6, axis=axis)
    k = "xyz".index(axis)
    exact = 2 * n * r * np.sin(np.pi / n) * (z1 - z0)
    analytic = 2 * np.pi * r * (z1 - z0)
    deficit = 1 - area(tri) / analytic
    print(f"cylinder n={n}: area {area(tri):.6e}, deficit {deficit:.3e} "
          f"(bound π²/(6n²) = {np.pi ** 2 / (6 * n * n):.3e})")
    assert area(tri) == pytest.approx(exact, rel=1e-12)
    assert 0 < deficit <= np.pi ** 2 / (6 * n * n)
    nrm, _ = normals_and_areas(tri)
    c = tri.mean(axis=1)
    radial = c.copy()
    radial[:, k] = 0.0
    assert np.all(np.einsum("ij,ij->i", nrm, -radial) > 0)
    assert np.abs(nrm[:, k]).max() < 1e-12
    assert np.allclose(np.delete(tri.reshape(-1, 3), k, axis=1).__pow__(2).sum(1), r * r)
    assert tri[..., k].min() == z0 and tri[..., k].max() == z1


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_drum_is_closed_with_inward_normals(axis):
    r, z0, z1, n, nr = 0.05, -0.01, 0.01, 60, 8
    tri = shapes.drum(r, z0, z1, n, 4, axis=axis, n_radial=nr)
    cap = n / 2 * r * r * np.sin(2 * np.pi / n)
    side = 2 * n * r * np.sin(np.pi / n) * (z1 - z0)
    assert area(tri) == pytest.approx(side + 2 * cap, rel=1e-12)
    analytic = 2 * np.pi * r * (z1 - z0) + 2 * np.pi * r * r
    assert 0 < 1 - area(tri) / analytic <= 2 * (np.pi / n) ** 2 / 3
    uses, consistent = edge_uses(tri)
    assert uses == {2} and consistent
    assert signed_volume(tri) == pytest.approx(-cap * (z1 - z0), rel=1e-12)
    nrm, _ = normals_and_areas(tri)
    assert np.all(np.einsum("ij,ij->i", nrm, -tri.mean(axis=1)) > 0)


def test_cone_frustum_area_and_hopper_normals():
    rb, rt, z0, z1, n = 0.008, 0.04, 0.02, 0.08, 48
    tri = shapes.cone_frustum(rb, rt, z0, z1, n, 6)
    H, dr, x = z1 - z0, rt - rb, np.pi / n
    exact = n * np.sin(x) * (rb + rt) * np.sqrt(H * H + (dr * np.cos(x)) ** 2)
    analytic = np.pi * (rb + rt) * np.sqrt(H * H + dr * dr)
    deficit = 1 - area(tri) / analytic
    print(f"frustum n={n}: deficit {deficit:.3e} (bound 2x²/3 = {2 * x * x / 3:.3e})")
    assert area(tri) == pytest.approx(exact, rel=1e-12)
    assert 0 < deficit <= 2 * x * x / 3
    nrm, _ = normals_and_areas(tri)
    radial = tri.mean(axis=1) * [1, 1, 0]
    assert np.all(np.einsum("ij,ij->i", nrm, -radial) > 0)
    assert np.all(nrm[:, 2] > 0)       # a hopper's inner wall faces up, to the grains on it
    cone = shapes.cone_frustum(0.0, 0.03, 0.0, 0.05, 16, 3)      # a tip: no zero-area facet
    assert cone.shape[0] == 16 * (2 * 3 - 1) and normals_and_areas(cone)[1].min() > 0


def test_disc_flip_and_transforms():
    d = shapes.disc(0.035, 0.15, 24, 3)
    n, _ = normals_and_areas(d)
    assert area(d) == pytest.approx(12 * 0.035 ** 2 * np.sin(2 * np.pi / 24), rel=1e-12)
    assert np.allclose(n, [0, 0, 1]) and np.all(d[..., 2] == 0.15)
    assert np.allclose(normals_and_areas(shapes.flip(d))[0], [0, 0, -1])
    moved = shapes.translate(d, (1, 2, 3))
    assert np.allclose(moved - d, [1, 2, 3])
    turned = shapes.rotate(shapes.rectangle((0, 0, 0), (1, 0, 0), (0, 1, 0)), (1, 0, 0), 90)
    assert np.allclose(normals_and_areas(turned)[0], [0, -1, 0])
    assert np.allclose(shapes.rotate([[[1, 0, 0]] * 3], (0, 0, 1), 90, origin=(1, 1, 0)),
                       [[[2, 1, 0]] * 3])
    box = shapes.box((0, 0, 0), (1, 1, 1), 2)
    assert area(shapes.scale(box, 2.0)) == pytest.approx(4 * area(box))
    mirrored = shapes.scale(box, (-1, 1, 1))          # still inward after a mirror
    assert signed_volume(mirrored) == pytest.approx(-1.0)
    with pytest.raises(ValueError):
        shapes.cylinder(0.01, 0.0, 0.1, 2)


def _make_stl():
    spec = importlib.util.spec_from_file_location(
        "make_stl", REPO / "examples" / "geometry" / "make_stl.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_example_meshes_are_what_make_stl_writes(tmp_path):
    make_stl = _make_stl()
    make_stl.main(tmp_path)
    for rel, tri in make_stl.meshes().items():
        fresh, dropped = read_stl(tmp_path / rel)
        assert dropped == 0 and np.array_equal(fresh, tri)
        committed = REPO / "examples" / rel
        if committed.exists():        # stale committed files would mislead the examples
            assert np.array_equal(read_stl(committed)[0], tri), rel
    drum = make_stl.meshes()["drum/meshes/drum.stl"]
    assert np.allclose(drum.reshape(-1, 3).min(0), [-0.05, -0.01, -0.05])
    hopper = make_stl.meshes()["hopper/meshes/hopper.stl"]
    uses, consistent = edge_uses(hopper)
    assert uses == {1, 2} and consistent          # open at outlet and top, no crack between
