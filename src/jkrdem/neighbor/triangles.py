"""Which triangles each particle may touch: a bin grid over the triangles, rebuilt with the
particle neighbour list or when a mesh has moved more than half the skin.

Each triangle is entered in every cell its bounding box (grown by the cutoff) overlaps; a
particle then tests only the triangles of its own cell, exactly (closest point), against
r_i + reach + skin. The grid is capped at ``MAX_CELLS`` so a large, coarse mesh costs memory
in proportion to its triangles rather than to the volume it spans.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..contact.triangle_geometry import point_triangle_distance

MAX_CELLS = 1 << 21


@njit(cache=True)
def _bounds(tris):
    """Lower and upper corner of the box around all triangles (a compiled pass: a moving mesh
    has its candidates rebuilt often)."""
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for t in range(tris.shape[0]):
        for c in range(3):
            for d in range(3):
                lo[d] = min(lo[d], tris[t, c, d])
                hi[d] = max(hi[d], tris[t, c, d])
    return lo, hi


@njit(cache=True)
def _bin_triangles(tris, lo, inv_h, dims, grow):
    """CSR cell -> triangles: every cell the triangle's box grown by ``grow`` overlaps."""
    ncell = dims[0] * dims[1] * dims[2]
    count = np.zeros(ncell + 1, dtype=np.int64)
    ntri = tris.shape[0]
    ranges = np.empty((ntri, 6), dtype=np.int64)
    for t in range(ntri):
        for d in range(3):
            mn = min(tris[t, 0, d], tris[t, 1, d], tris[t, 2, d]) - grow
            mx = max(tris[t, 0, d], tris[t, 1, d], tris[t, 2, d]) + grow
            ranges[t, 2 * d] = max(0, min(dims[d] - 1, int(math.floor((mn - lo[d]) * inv_h))))
            ranges[t, 2 * d + 1] = max(0, min(dims[d] - 1, int(math.floor((mx - lo[d]) * inv_h))))
        for cx in range(ranges[t, 0], ranges[t, 1] + 1):
            for cy in range(ranges[t, 2], ranges[t, 3] + 1):
                for cz in range(ranges[t, 4], ranges[t, 5] + 1):
                    count[(cx * dims[1] + cy) * dims[2] + cz + 1] += 1
    for c in range(ncell):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    items = np.empty(count[ncell], dtype=np.int64)
    for t in range(ntri):
        for cx in range(ranges[t, 0], ranges[t, 1] + 1):
            for cy in range(ranges[t, 2], ranges[t, 3] + 1):
                for cz in range(ranges[t, 4], ranges[t, 5] + 1):
                    c = (cx * dims[1] + cy) * dims[2] + cz
                    items[fill[c]] = t
                    fill[c] += 1
    return count, items


# numpy's error model: a degenerate triangle's zero divisor gives inf, not an exception inside
# the parallel loop (numba reports those as SystemError)
@njit(cache=True, parallel=True, error_model="numpy")
def _candidates(x, radius, extra, tris, lo, inv_h, dims, cell_start, cell_items):
    n = x.shape[0]
    cell = np.full(n, -1, dtype=np.int64)
    count = np.zeros(n + 1, dtype=np.int64)
    for i in prange(n):
        cx = int(math.floor((x[i, 0] - lo[0]) * inv_h))
        cy = int(math.floor((x[i, 1] - lo[1]) * inv_h))
        cz = int(math.floor((x[i, 2] - lo[2]) * inv_h))
        if not (0 <= cx < dims[0] and 0 <= cy < dims[1] and 0 <= cz < dims[2]):
            continue
        cid = (cx * dims[1] + cy) * dims[2] + cz
        cell[i] = cid
        cut = radius[i] + extra
        k = 0
        for m in range(cell_start[cid], cell_start[cid + 1]):
            if point_triangle_distance(x[i, 0], x[i, 1], x[i, 2], tris[cell_items[m]]) < cut:
                k += 1
        count[i + 1] = k
    for i in range(n):
        count[i + 1] += count[i]
    out = np.empty(count[n], dtype=np.int64)
    for i in prange(n):
        cid = cell[i]
        if cid < 0:
            continue
        cut = radius[i] + extra
        k = count[i]
        for m in range(cell_start[cid], cell_start[cid + 1]):
            t = cell_items[m]
            if point_triangle_distance(x[i, 0], x[i, 1], x[i, 2], tris[t]) < cut:
                out[k] = t
                k += 1
    return count, out


def triangle_candidates(x: np.ndarray, radius: np.ndarray, tris: np.ndarray, extra: float):
    """(start, tri) CSR: per particle, the triangles closer than r_i + ``extra``."""
    n = x.shape[0]
    if tris.shape[0] == 0 or n == 0:
        return np.zeros(n + 1, dtype=np.int64), np.zeros(0, dtype=np.int64)
    r_max = float(radius.max())
    grow = r_max + extra
    lo, hi = _bounds(tris)
    lo -= grow
    hi += grow
    span = np.maximum(hi - lo, 1e-12)
    h = max(2.0 * grow, float(np.prod(span) / MAX_CELLS) ** (1.0 / 3.0))
    dims = np.maximum(1, np.ceil(span / h)).astype(np.int64)
    inv_h = 1.0 / h
    # cells a triangle is entered in: its box grown by the largest cutoff
    start, items = _bin_triangles(tris, lo, inv_h, dims, grow)
    return _candidates(x, radius, extra, tris, lo, inv_h, dims, start, items)
