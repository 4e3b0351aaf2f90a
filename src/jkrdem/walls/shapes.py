"""Triangle-mesh generators for walls, insertion faces, tests and benchmarks (pure numpy).

Every function returns float64 triangles of shape (ntri, 3, 3) (triangle, corner, xyz), ready
for :func:`jkrdem.io.stl.write_stl` or a mesh wall.

Orientation: a triangle's normal is ``(v1 - v0) × (v2 - v0)`` (right-hand rule: the corners run
counter-clockwise seen from the side the normal points to), as LIGGGHTS and STL readers take it.
Closed shapes (:func:`box`, :func:`cylinder`, :func:`drum`, :func:`cone_frustum`) have their
normals pointing inward, to the particles they hold; :func:`rectangle` and :func:`disc` say
which way theirs point. Mesh contacts are two-sided, so the orientation only matters for output
(pressure sign, ParaView shading) and for insertion faces.

Curved surfaces are inscribed polygons: the corners lie on the exact surface, so a cylinder of
``n`` facets around has the area ``2 n r sin(π/n) L`` instead of ``2 π r L`` (relative deficit
about π²/(6 n²)); see the functions for the exact areas.
"""
from __future__ import annotations

import numpy as np

_AXES = {"x": (1, 2, 0), "y": (2, 0, 1), "z": (0, 1, 2)}


def _grid(p: np.ndarray, alternate: bool = False) -> np.ndarray:
    """Two triangles per cell of a (nu+1, nv+1, 3) grid of points, normals along du × dv."""
    p00, p10, p11, p01 = p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]
    a = np.stack([np.stack([p00, p10, p11], -2), np.stack([p00, p11, p01], -2)], 2)
    if alternate:      # the other diagonal on the odd cells of a checkerboard
        b = np.stack([np.stack([p00, p10, p01], -2), np.stack([p10, p11, p01], -2)], 2)
        i, j = np.indices(p00.shape[:2])
        a = np.where(((i + j) % 2 == 1)[:, :, None, None, None], b, a)
    return np.ascontiguousarray(a.reshape(-1, 3, 3), dtype=np.float64)


def rectangle(corner, edge_u, edge_v, nu: int = 1, nv: int = 1, *,
              alternate: bool = False) -> np.ndarray:
    """A flat parallelogram ``corner + s·edge_u + t·edge_v`` (0 ≤ s, t ≤ 1) cut into nu × nv
    cells of two triangles each (2 nu nv triangles), normals along
    ``edge_u × edge_v``. ``alternate`` flips the diagonal on every other cell (a checkerboard),
    which avoids a preferred direction. Area: ``|edge_u × edge_v|``, exactly."""
    nu, nv = _count(nu, "nu"), _count(nv, "nv")
    c, u, v = (np.asarray(a, dtype=np.float64).reshape(3) for a in (corner, edge_u, edge_v))
    s = np.linspace(0.0, 1.0, nu + 1)[:, None, None]
    t = np.linspace(0.0, 1.0, nv + 1)[None, :, None]
    return _grid(c + s * u + t * v, alternate)


def box(lo, hi, n_per_edge=1, open_top: bool = False, *, alternate: bool = False) -> np.ndarray:
    """The six faces of the box [lo, hi] (without the z = hi face with ``open_top``), normals
    inward; ``n_per_edge`` cells along each edge (an int, or one per axis). Area:
    ``2 (LxLy + LyLz + LzLx)`` (less LxLy when open), exactly."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    n = np.broadcast_to(np.asarray(n_per_edge), (3,))
    if np.any(hi <= lo):
        raise ValueError(f"box needs lo < hi on every axis, got {lo} and {hi}")
    e = np.eye(3) * (hi - lo)
    faces = []
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3          # e_b × e_c = e_a
        faces.append(rectangle(lo, e[b], e[c], n[b], n[c], alternate=alternate))   # +e_a
        if not (open_top and a == 2):
            top = lo + e[a]
            faces.append(rectangle(top, e[c], e[b], n[c], n[b], alternate=alternate))  # -e_a
    return np.concatenate(faces)


def _frame(axis: str) -> np.ndarray:
    """Rows: the world axes that the local (across1, across2, along) axes map to (a cyclic
    permutation, so a proper rotation and orientations are kept)."""
    if axis not in _AXES:
        raise ValueError(f"axis must be one of x, y, z, got {axis!r}")
    return np.eye(3)[list(_AXES[axis])]


def _ring(radius: float, n_around: int) -> np.ndarray:
    theta = 2.0 * np.pi * np.arange(n_around + 1) / n_around
    theta[-1] = 0.0                            # the seam closes on the same corners exactly
    return np.column_stack([radius * np.cos(theta), radius * np.sin(theta)])


def cone_frustum(r_bottom: float, r_top: float, z0: float, z1: float, n_around: int,
                 n_along: int = 1, *, axis: str = "z") -> np.ndarray:
    """The lateral surface of a cone frustum around ``axis`` through the origin, radius
    ``r_bottom`` at the axial coordinate ``z0`` and ``r_top`` at ``z1`` (a hopper has
    r_bottom < r_top), normals toward the axis. A radius may be 0 (a cone's tip; its
    zero-area triangles are left out). Area: ``n sin(π/n) (r_b + r_t) sqrt(H² + (Δr cos(π/n))²)``
    (planar trapezoid facets), against ``π (r_b + r_t) sqrt(H² + Δr²)`` for the exact cone."""
    n_around, n_along = _count(n_around, "n_around", 3), _count(n_along, "n_along")
    if z1 <= z0:
        raise ValueError(f"the frustum needs z0 < z1, got {z0} and {z1}")
    if r_bottom < 0 or r_top < 0 or r_bottom == r_top == 0:
        raise ValueError("the frustum radii must be >= 0 and not both 0")
    unit = _ring(1.0, n_around)
    s = np.linspace(0.0, 1.0, n_along + 1)
    r = r_bottom + s * (r_top - r_bottom)
    z = z0 + s * (z1 - z0)
    # grid over (along, around): d_along × d_around points to the axis
    local = np.concatenate([r[:, None, None] * unit[None, :, :],
                            np.broadcast_to(z[:, None, None], (n_along + 1, n_around + 1, 1))],
                           axis=2)
    tri = _grid(local)
    tri = tri[np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1) > 0]
    return tri @ _frame(axis)


def cylinder(radius: float, z0: float, z1: float, n_around: int, n_along: int = 1, *,
             axis: str = "z", caps: bool = False, n_radial: int = 1) -> np.ndarray:
    """A cylinder of ``radius`` around ``axis`` through the origin, from the axial coordinate
    ``z0`` to ``z1``, normals toward the axis; ``caps`` closes both ends with discs of
    ``n_radial`` rings, normals inward. Area of the side: ``2 n r sin(π/n) (z1 - z0)``; of
    each cap: ``(n/2) r² sin(2π/n)``."""
    side = cone_frustum(radius, radius, z0, z1, n_around, n_along, axis=axis)
    if not caps:
        return side
    bottom = disc(radius, z0, n_around, n_radial, axis=axis)           # normal +axis: inward
    top = flip(disc(radius, z1, n_around, n_radial, axis=axis))
    return np.concatenate([side, bottom, top])


def drum(radius: float, z0: float, z1: float, n_around: int, n_along: int = 1, *,
         axis: str = "z", n_radial: int = 1) -> np.ndarray:
    """A closed cylinder (rotating drum): :func:`cylinder` with caps, normals inward."""
    return cylinder(radius, z0, z1, n_around, n_along, axis=axis, caps=True, n_radial=n_radial)


def disc(radius: float, z: float, n_around: int, n_radial: int = 1, *,
         axis: str = "z") -> np.ndarray:
    """A flat disc (inscribed polygon) of ``radius`` at the axial coordinate ``z``, centred on
    ``axis``, normal along +axis (:func:`flip` turns it): a fan of ``n_around`` triangles
    around the centre and ``n_radial - 1`` rings of quads split in two. Area:
    ``(n/2) r² sin(2π/n)``."""
    n_around, n_radial = _count(n_around, "n_around", 3), _count(n_radial, "n_radial")
    unit = _ring(1.0, n_around)
    rho = radius * np.arange(1, n_radial + 1) / n_radial
    zcol = np.full((n_around, 1), float(z))
    fan = np.stack([np.column_stack([np.zeros((n_around, 2)), zcol]),
                    np.column_stack([rho[0] * unit[:-1], zcol]),
                    np.column_stack([rho[0] * unit[1:], zcol])], axis=1)
    parts = [fan]
    if n_radial > 1:
        # grid over (around, outward): d_around × d_outward = -axis, so flip
        pts = np.concatenate([rho[None, :, None] * unit[:, None, :],
                              np.full((n_around + 1, n_radial, 1), float(z))], axis=2)
        parts.append(flip(_grid(pts)))
    return np.concatenate(parts) @ _frame(axis)


# -- transforms ------------------------------------------------------------------------------
def translate(triangles, offset) -> np.ndarray:
    """The triangles moved by ``offset``."""
    return np.asarray(triangles, dtype=np.float64) + np.asarray(offset, dtype=np.float64)


def rotate(triangles, axis, degrees: float, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The triangles rotated by ``degrees`` (right-handed about ``axis``) around ``origin``
    (degrees, as ``fix mesh/surface rotate``)."""
    k = np.asarray(axis, dtype=np.float64)
    k = k / np.linalg.norm(k)
    a = np.radians(degrees)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    rot = np.eye(3) + np.sin(a) * kx + (1 - np.cos(a)) * kx @ kx      # Rodrigues
    o = np.asarray(origin, dtype=np.float64)
    return (np.asarray(triangles, dtype=np.float64) - o) @ rot.T + o


def scale(triangles, factor, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The triangles scaled by ``factor`` (a number or one per axis) about ``origin``. A
    mirroring factor (negative product) also reverses the corner order, so that normals that
    pointed inward still do."""
    f = np.broadcast_to(np.asarray(factor, dtype=np.float64), (3,))
    if np.any(f == 0):
        raise ValueError("a scale factor of 0 flattens the mesh")
    o = np.asarray(origin, dtype=np.float64)
    out = (np.asarray(triangles, dtype=np.float64) - o) * f + o
    return flip(out) if np.prod(f) < 0 else out


def flip(triangles) -> np.ndarray:
    """The triangles with their normals reversed (corners 1 and 2 swapped)."""
    return np.ascontiguousarray(np.asarray(triangles, dtype=np.float64)[:, [0, 2, 1]])


def _count(n, what: str, minimum: int = 1) -> int:
    if int(n) != n or n < minimum:
        raise ValueError(f"{what} must be an integer >= {minimum}, got {n}")
    return int(n)
