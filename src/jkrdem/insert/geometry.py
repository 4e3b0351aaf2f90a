"""Where insertion puts particles: uniform random points in a region (optionally shrunk by each
particle's radius, LIGGGHTS ``all_in yes``), which particles a region holds, its volume, and
uniform random points on a planar triangulated face (``insert/stream``). All vectorised.
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from ..core.region import AXES, Block, Cylinder, Sphere

REGION_STYLES = (Block, Sphere, Cylinder)


def check_region(region, rid: str) -> None:
    if not isinstance(region, REGION_STYLES):
        raise InputError(f"insertion into region '{rid}' of style {type(region).__name__} is not "
                         "supported (block, sphere, cylinder are)", token=rid)


def region_volume(region) -> float:
    if isinstance(region, Block):
        return float(np.prod(np.subtract(region.hi, region.lo)))
    if isinstance(region, Sphere):
        return 4.0 / 3.0 * math.pi * region.radius ** 3
    return math.pi * region.radius ** 2 * (region.hi - region.lo)


def sample_region(region, rng: np.random.Generator, shrink: np.ndarray) -> np.ndarray:
    """One uniform random point per entry of ``shrink`` in the region shrunk by that distance
    (0 for centre-in-region). Rows whose shrunk region is empty come back as NaN."""
    m = shrink.shape[0]
    s = shrink[:, None]
    if isinstance(region, Block):
        lo, hi = np.asarray(region.lo), np.asarray(region.hi)
        width = hi - lo - 2.0 * s
        x = lo + s + rng.random((m, 3)) * width
        x[np.any(width < 0, axis=1)] = np.nan
        return x
    if isinstance(region, Sphere):
        d = rng.standard_normal((m, 3))
        d /= np.maximum(np.linalg.norm(d, axis=1), 1e-300)[:, None]
        rad = (region.radius - shrink) * np.cbrt(rng.random(m))
        x = np.asarray(region.center) + d * rad[:, None]
        x[region.radius - shrink < 0] = np.nan
        return x
    a = AXES.index(region.axis)
    i, j = region._across
    u = rng.random((m, 3))
    rad = (region.radius - shrink) * np.sqrt(u[:, 0])
    phi = 2.0 * math.pi * u[:, 1]
    length = region.hi - region.lo - 2.0 * shrink
    x = np.empty((m, 3))
    x[:, i] = region.c1 + rad * np.cos(phi)
    x[:, j] = region.c2 + rad * np.sin(phi)
    x[:, a] = region.lo + shrink + u[:, 2] * length
    x[(region.radius - shrink < 0) | (length < 0)] = np.nan
    return x


def inside(region, x: np.ndarray, r: np.ndarray | None) -> np.ndarray:
    """Centre in the region (``r`` None) or the whole sphere of radius r in it (all_in)."""
    if r is None:
        return region.contains(x)
    rr = r[:, None]
    if isinstance(region, Block):
        return np.all((x - rr >= np.asarray(region.lo)) & (x + rr <= np.asarray(region.hi)),
                      axis=1)
    if isinstance(region, Sphere):
        return np.linalg.norm(x - np.asarray(region.center), axis=1) + r <= region.radius
    a = AXES.index(region.axis)
    i, j = region._across
    rho = np.hypot(x[:, i] - region.c1, x[:, j] - region.c2)
    return (rho + r <= region.radius) & (x[:, a] - r >= region.lo) & (x[:, a] + r <= region.hi)


def outside_box(x: np.ndarray, box) -> np.ndarray:
    """Points beyond a fixed or periodic face of the box (shrink-wrapped axes follow the
    particles, so nothing is outside along them)."""
    hard = box.fixed | box.periodic
    return np.any(hard & ((x < box.lo) | (x >= box.hi)), axis=1)


def clipped_volume(region, box, rng: np.random.Generator, ntry: int) -> float:
    """Volume of the region inside the box: exact when the region lies within it, otherwise
    Monte Carlo with ``ntry`` points (LIGGGHTS ``ntry_mc``)."""
    lo, hi = region.bounds()
    hard = box.fixed | box.periodic
    if not np.any(hard & ((lo < box.lo) | (hi > box.hi))):
        return region_volume(region)
    pts = sample_region(region, rng, np.zeros(ntry))
    return region_volume(region) * float(np.mean(~outside_box(pts, box)))


# -- planar faces (insert/stream) ---------------------------------------------------------
class PlanarFace:
    """A planar set of triangles: unit normal, area-weighted sampling, and the boundary
    edges (used by one triangle only) for ``all_in`` (points at least r from the boundary)."""

    def __init__(self, vertices, name: str):
        v = np.asarray(vertices, dtype=np.float64)
        if v.ndim != 3 or v.shape[1:] != (3, 3) or v.shape[0] == 0:
            raise InputError(f"insertion face '{name}' must be triangles of shape (n, 3, 3), "
                             f"got {v.shape}", token=name)
        cross = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        area2 = np.linalg.norm(cross, axis=1)
        keep = area2 > 1e-14 * max(float(area2.max()), 1e-300)
        if not keep.any():
            raise InputError(f"insertion face '{name}' has no triangle of nonzero area", token=name)
        v, cross, area2 = v[keep], cross[keep], area2[keep]
        n = cross / area2[:, None]
        n0 = n[int(np.argmax(area2))]
        size = float(np.ptp(v.reshape(-1, 3), axis=0).max())
        offset = (v.reshape(-1, 3) - v[0, 0]) @ n0
        if np.any(np.abs(np.abs(n @ n0) - 1.0) > 1e-6) or np.any(np.abs(offset) > 1e-9 * size):
            raise InputError(f"insertion face '{name}' must be planar (LIGGGHTS requires it too)",
                             token=name)
        self.vertices = v
        self.normal = n0
        self.point = v[0, 0].copy()
        self.cum_area = np.cumsum(area2) / area2.sum()
        self.area = 0.5 * float(area2.sum())
        self.bounds = (v.reshape(-1, 3).min(axis=0), v.reshape(-1, 3).max(axis=0))
        self.edges = _boundary_edges(v)

    def sample(self, rng: np.random.Generator, m: int) -> np.ndarray:
        tri = np.searchsorted(self.cum_area, rng.random(m) * self.cum_area[-1], side="right")
        tri = np.minimum(tri, self.vertices.shape[0] - 1)
        u = rng.random((m, 2))
        flip = u.sum(axis=1) > 1.0
        u[flip] = 1.0 - u[flip]
        t = self.vertices[tri]
        return t[:, 0] + u[:, :1] * (t[:, 1] - t[:, 0]) + u[:, 1:] * (t[:, 2] - t[:, 0])

    def edge_distance(self, p: np.ndarray) -> np.ndarray:
        """Distance of in-plane points to the nearest boundary edge."""
        a, b = self.edges[:, 0], self.edges[:, 1]
        ab = b - a
        out = np.empty(p.shape[0])
        for s in range(0, p.shape[0], 4096):      # chunks bound the (points x edges) temporary
            q = p[s:s + 4096, None, :] - a[None]
            t = np.clip(np.einsum("pek,ek->pe", q, ab) / np.einsum("ek,ek->e", ab, ab), 0, 1)
            d = q - t[..., None] * ab[None]
            out[s:s + 4096] = np.sqrt(np.einsum("pek,pek->pe", d, d).min(axis=1))
        return out


def _boundary_edges(v: np.ndarray) -> np.ndarray:
    """Edges that belong to one triangle only; shared corners found by rounded coordinates."""
    scale = float(np.ptp(v.reshape(-1, 3), axis=0).max()) or 1.0
    keys = np.round(v.reshape(-1, 3) / (1e-9 * scale)).astype(np.int64)
    _, vid = np.unique(keys, axis=0, return_inverse=True)
    vid = vid.reshape(-1, 3)
    pairs = np.concatenate([vid[:, [0, 1]], vid[:, [1, 2]], vid[:, [2, 0]]])
    ends = np.concatenate([v[:, [0, 1]], v[:, [1, 2]], v[:, [2, 0]]])
    _, inv, count = np.unique(np.sort(pairs, axis=1), axis=0, return_inverse=True,
                              return_counts=True)
    return ends[count[inv.ravel()] == 1]
