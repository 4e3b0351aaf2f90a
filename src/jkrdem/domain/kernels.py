"""Compiled passes over a rank's particles at each neighbour-list build: who owns each one,
and which other ranks need it as a ghost (``grid.Grid`` gives them the grid's arrays)."""
import numpy as np
from numba import njit


@njit(cache=True)
def owners(x, lo, length, periodic, cuts, cut_start, shape):
    """The rank of each point: along each axis the slab whose cuts (fractions of the box,
    ``cuts[cut_start[a]:cut_start[a + 1]]``) hold it, through the periodic wrap."""
    n = x.shape[0]
    out = np.empty(n, dtype=np.int64)
    for i in range(n):
        rank = 0
        stride = 1
        for a in range(3):
            frac = (x[i, a] - lo[a]) / length[a]
            if periodic[a]:
                frac -= np.floor(frac)
            k = 0
            for c in range(cut_start[a] + 1, cut_start[a + 1] - 1):
                if frac >= cuts[c]:
                    k += 1
            rank += k * stride
            stride *= shape[a]
        out[i] = rank
    return out


@njit(cache=True)
def ghost_rows(x, brick_lo, brick_hi, length, periodic, me, cutoff):
    """Rows of ``x`` within ``cutoff`` of each other rank's brick along every axis (through
    periodic images), grouped by rank: (start per rank, rows)."""
    n = x.shape[0]
    nranks = brick_lo.shape[0]
    counts = np.zeros(nranks + 1, dtype=np.int64)
    for step in range(2):
        if step == 1:
            start = np.zeros(nranks + 1, dtype=np.int64)
            for r in range(nranks):
                start[r + 1] = start[r] + counts[r]
            rows = np.empty(start[nranks], dtype=np.int64)
            fill = start[:nranks].copy()
        for r in range(nranks):
            if r == me:
                continue
            # an axis the brick spans whole (not cut, or one slab of a periodic axis) leaves
            # every particle within reach along it: only the cut axes are measured
            span = np.empty(3, dtype=np.bool_)
            for a in range(3):
                lo, hi = brick_lo[r, a], brick_hi[r, a]
                if periodic[a]:
                    span[a] = hi - lo >= length[a]
                else:           # the outer bricks of a cut open axis reach to one infinity
                    span[a] = lo == -np.inf and hi == np.inf
            for i in range(n):
                near = True
                for a in range(3):
                    if span[a]:
                        continue
                    lo, hi = brick_lo[r, a], brick_hi[r, a]
                    d = max(lo - x[i, a], x[i, a] - hi, 0.0)
                    if periodic[a]:
                        for s in (length[a], -length[a]):
                            d = min(d, max(lo - x[i, a] - s, x[i, a] + s - hi, 0.0))
                    if d > cutoff:
                        near = False
                        break
                if near:
                    if step == 0:
                        counts[r] += 1
                    else:
                        rows[fill[r]] = i
                        fill[r] += 1
    return start, rows


@njit(cache=True)
def pack_motion(x, v, omega, rows):
    """x, v and ω of ``rows``, nine numbers a row: what a ghost needs every step."""
    buf = np.empty((rows.shape[0], 9))
    for k in range(rows.shape[0]):
        i = rows[k]
        for d in range(3):
            buf[k, d] = x[i, d]
            buf[k, 3 + d] = v[i, d]
            buf[k, 6 + d] = omega[i, d]
    return buf


@njit(cache=True)
def pack_forces(f, torque, first, count):
    """Force and torque of the ghost rows ``first .. first + count``, six numbers a row: what
    goes back to their owner after the contact forces."""
    buf = np.empty((count, 6))
    for k in range(count):
        for d in range(3):
            buf[k, d] = f[first + k, d]
            buf[k, 3 + d] = torque[first + k, d]
    return buf


@njit(cache=True)
def add_forces(f, torque, rows, buf):
    """The forces and torques of this rank's particles' ghost copies elsewhere, added in row
    order (a particle sent twice, through two periodic images, gets both)."""
    for k in range(rows.shape[0]):
        i = rows[k]
        for d in range(3):
            f[i, d] += buf[k, d]
            torque[i, d] += buf[k, 3 + d]


@njit(cache=True)
def unpack_motion(x, v, omega, first, buf):
    for k in range(buf.shape[0]):
        i = first + k
        for d in range(3):
            x[i, d] = buf[k, d]
            v[i, d] = buf[k, 3 + d]
            omega[i, d] = buf[k, 6 + d]

