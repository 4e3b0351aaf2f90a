"""Cell grid and the half Verlet list built from it (numba, O(N)).

Particles are sorted by cell before the build, so each cell is a contiguous index range and
the list walks memory in order. A pair (i, j) is stored once, under i < j, with the periodic
image that brings j next to i encoded as 0..26 (see ``image_shifts``).
"""
import numpy as np
from numba import njit, prange


@njit(cache=True)
def _coord(v, lo, inv_size, ncell):
    c = int((v - lo) * inv_size)
    if c < 0:
        return 0
    if c >= ncell:
        return ncell - 1
    return c


@njit(cache=True, parallel=True)
def cell_of(x, lo, inv_size, ncell):
    """Linear cell index of every particle (out-of-grid positions are clamped to the edge)."""
    out = np.empty(x.shape[0], dtype=np.int64)
    for i in prange(x.shape[0]):
        cx = _coord(x[i, 0], lo[0], inv_size[0], ncell[0])
        cy = _coord(x[i, 1], lo[1], inv_size[1], ncell[1])
        cz = _coord(x[i, 2], lo[2], inv_size[2], ncell[2])
        out[i] = (cz * ncell[1] + cy) * ncell[0] + cx
    return out


@njit(cache=True, parallel=True)
def wrap_periodic(x, image, lo, length, periodic):
    """Map positions back into the box on periodic axes, counting image crossings."""
    for i in prange(x.shape[0]):
        for d in range(3):
            if periodic[d]:
                k = np.floor((x[i, d] - lo[d]) / length[d])
                if k != 0.0:
                    x[i, d] -= k * length[d]
                    image[i, d] += int(k)


def image_shifts(length, periodic):
    """Shift vector for each image code (sx+1)*9 + (sy+1)*3 + (sz+1)."""
    s = np.zeros((27, 3))
    for sx in (-1, 0, 1):
        for sy in (-1, 0, 1):
            for sz in (-1, 0, 1):
                s[(sx + 1) * 9 + (sy + 1) * 3 + (sz + 1)] = np.array([sx, sy, sz]) * length * periodic
    return s


@njit(cache=True, inline="always")
def _neighbor_cell(c, o, n, periodic):
    """Cell coordinate c+o, or -1 when outside a non-periodic grid or a duplicate of an
    already visited periodic cell (grids of one or two cells)."""
    cn = c + o
    if periodic:
        if n == 1 and o != 0:
            return -1
        if n == 2 and o == -1:
            return -1
        return cn % n
    if cn < 0 or cn >= n:
        return -1
    return cn


@njit(cache=True, parallel=True)
def _scan(x, radius, cells, cell_start, ncell, periodic, length, extra, counts, nl_start,
          nl_j, nl_image, fill):
    n = x.shape[0]
    for i in prange(n):
        c = cells[i]
        cx = c % ncell[0]
        cy = (c // ncell[0]) % ncell[1]
        cz = c // (ncell[0] * ncell[1])
        k = nl_start[i] if fill else 0
        cnt = 0
        for oz in range(-1, 2):
            z = _neighbor_cell(cz, oz, ncell[2], periodic[2])
            if z < 0:
                continue
            for oy in range(-1, 2):
                y = _neighbor_cell(cy, oy, ncell[1], periodic[1])
                if y < 0:
                    continue
                for ox in range(-1, 2):
                    xx = _neighbor_cell(cx, ox, ncell[0], periodic[0])
                    if xx < 0:
                        continue
                    nc = (z * ncell[1] + y) * ncell[0] + xx
                    for j in range(cell_start[nc], cell_start[nc + 1]):
                        if j <= i:
                            continue
                        code = 13
                        dsq = 0.0
                        for d in range(3):
                            dd = x[i, d] - x[j, d]
                            if periodic[d]:
                                s = -np.round(dd / length[d])
                                dd += s * length[d]
                                code += int(s) * (9 if d == 0 else (3 if d == 1 else 1))
                            dsq += dd * dd
                        cut = radius[i] + radius[j] + extra
                        if dsq < cut * cut:
                            if fill:
                                nl_j[k] = j
                                nl_image[k] = code
                                k += 1
                            cnt += 1
        counts[i] = cnt


def build_half_list(x, radius, cells, cell_start, ncell, periodic, length, extra):
    """CSR half list (start, j, image) of pairs closer than r_i + r_j + extra."""
    n = x.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    start = np.zeros(n + 1, dtype=np.int64)
    empty_i = np.zeros(0, dtype=np.int32)
    empty_b = np.zeros(0, dtype=np.int8)
    _scan(x, radius, cells, cell_start, ncell, periodic, length, extra, counts, start,
          empty_i, empty_b, False)
    np.cumsum(counts, out=start[1:])
    nl_j = np.empty(start[-1], dtype=np.int32)
    nl_image = np.empty(start[-1], dtype=np.int8)
    _scan(x, radius, cells, cell_start, ncell, periodic, length, extra, counts, start,
          nl_j, nl_image, True)
    return start, nl_j, nl_image


@njit(cache=True, parallel=True)
def moved_beyond(x, x_ref, limit):
    """True when some particle moved more than ``limit`` since the last build."""
    lsq = limit * limit
    hits = 0
    for i in prange(x.shape[0]):
        d0 = x[i, 0] - x_ref[i, 0]
        d1 = x[i, 1] - x_ref[i, 1]
        d2 = x[i, 2] - x_ref[i, 2]
        if d0 * d0 + d1 * d1 + d2 * d2 > lsq:
            hits += 1
    return hits > 0
