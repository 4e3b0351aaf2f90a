"""Overlap check for insertion (LIGGGHTS ``overlapcheck yes``), numba-compiled.

A linked-cell grid holds the particles already near the insertion volume and every particle
accepted so far. Particles are tried in order, each with its batch of candidate centres in
turn; a candidate is accepted if it overlaps nothing in the grid (distance >= r_i + r_j;
touching is allowed), and then joins the grid, so later particles see it. Cells are at least one largest diameter wide, so the 27
cells around a candidate hold every possible partner. Periodic axes span the whole box and use
the minimum image.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..core.errors import InputError

_MAX_CELLS = 2_000_000


@njit(cache=True)
def _coord(v, lo, inv, n, periodic, length):
    if periodic:
        t = (v - lo) / length
        t -= np.floor(t)
        c = int(t * n)
    else:
        c = int((v - lo) * inv)
    if c < 0:
        return 0
    if c >= n:
        return n - 1
    return c


@njit(cache=True)
def _neighbor(c, o, n, periodic):
    """Cell c+o, or -1 outside a non-periodic grid or for a periodic cell visited already."""
    if periodic:
        if n == 1 and o != 0:
            return -1
        if n == 2 and o == -1:
            return -1
        return (c + o) % n
    if c + o < 0 or c + o >= n:
        return -1
    return c + o


@njit(cache=True)
def _cell_of(p, lo, inv, ncell, periodic, length):
    cx = _coord(p[0], lo[0], inv[0], ncell[0], periodic[0], length[0])
    cy = _coord(p[1], lo[1], inv[1], ncell[1], periodic[1], length[1])
    cz = _coord(p[2], lo[2], inv[2], ncell[2], periodic[2], length[2])
    return cx, cy, cz


@njit(cache=True)
def _free(p, r, xs, rs, head, nxt, lo, inv, ncell, periodic, length):
    cx, cy, cz = _cell_of(p, lo, inv, ncell, periodic, length)
    for ox in range(-1, 2):
        nx = _neighbor(cx, ox, ncell[0], periodic[0])
        if nx < 0:
            continue
        for oy in range(-1, 2):
            ny = _neighbor(cy, oy, ncell[1], periodic[1])
            if ny < 0:
                continue
            for oz in range(-1, 2):
                nz = _neighbor(cz, oz, ncell[2], periodic[2])
                if nz < 0:
                    continue
                j = head[(nz * ncell[1] + ny) * ncell[0] + nx]
                while j >= 0:
                    d2 = 0.0
                    for a in range(3):
                        d = p[a] - xs[j, a]
                        if periodic[a]:
                            d -= length[a] * np.round(d / length[a])
                        d2 += d * d
                    reach = r + rs[j]
                    if d2 < reach * reach:
                        return False
                    j = nxt[j]
    return True


@njit(cache=True)
def _store(p, r, xs, rs, count, head, nxt, lo, inv, ncell, periodic, length):
    k = count[0]
    xs[k] = p
    rs[k] = r
    cx, cy, cz = _cell_of(p, lo, inv, ncell, periodic, length)
    c = (cz * ncell[1] + cy) * ncell[0] + cx
    nxt[k] = head[c]
    head[c] = k
    count[0] = k + 1


@njit(cache=True)
def _fill(x, r, xs, rs, count, head, nxt, lo, inv, ncell, periodic, length):
    for i in range(x.shape[0]):
        _store(x[i], r[i], xs, rs, count, head, nxt, lo, inv, ncell, periodic, length)


@njit(cache=True)
def _place(cand, rad, tries, xs, rs, count, head, nxt, lo, inv, ncell, periodic, length, out):
    """Particle k has candidates cand[k*tries : (k+1)*tries], tried in order; the first free
    one is taken (out[k] = its number) before particle k+1 is tried. The first particle that
    finds no free candidate stops the pass (out[k] = -1 for it and all after it), so a later,
    smaller particle never takes the room of an earlier one. Returns how many were tried."""
    for k in range(rad.shape[0]):
        for t in range(tries):
            p = cand[k * tries + t]
            if not (np.isfinite(p[0]) and np.isfinite(p[1]) and np.isfinite(p[2])):
                continue
            if _free(p, rad[k], xs, rs, head, nxt, lo, inv, ncell, periodic, length):
                _store(p, rad[k], xs, rs, count, head, nxt, lo, inv, ncell, periodic, length)
                out[k] = t
                break
        if out[k] < 0:
            return k + 1
    return rad.shape[0]


class OverlapGrid:
    """Grid over [lo, hi] (the box along periodic axes) holding up to ``capacity`` spheres
    no larger than ``r_max``."""

    def __init__(self, box, lo, hi, r_max: float, capacity: int):
        periodic = box.periodic.copy()
        lo = np.where(periodic, box.lo, np.asarray(lo, dtype=np.float64))
        hi = np.where(periodic, box.hi, np.asarray(hi, dtype=np.float64))
        length = np.maximum(hi - lo, 1e-300)
        if not (np.isfinite(length).all() and length.max() <= 1e100):
            raise InputError(f"insertion region spans {length.max():g}: beyond ±1e100 no "
                             "particle can be placed apart from another", token="region")
        # the cell count in floating point: a region of 1e20 m over millimetre cells overflows
        # int64 (a negative or wrapped count gave a crash or 'negative dimensions')
        size = max(2.0 * r_max, float(length.max()) / _MAX_CELLS, 1e-300)
        while np.prod(np.maximum(1.0, np.floor(length / size))) > _MAX_CELLS:
            size *= 1.26
        ncell = np.maximum(1, np.floor(length / size)).astype(np.int64)
        self.lo, self.length, self.ncell, self.periodic = lo, length, ncell, periodic
        self.inv = ncell / length
        self.head = np.full(int(np.prod(ncell)), -1, dtype=np.int64)
        self.xs = np.zeros((capacity, 3))
        self.rs = np.zeros(capacity)
        self.nxt = np.full(capacity, -1, dtype=np.int64)
        self.count = np.zeros(1, dtype=np.int64)

    def _args(self):
        return (self.xs, self.rs, self.count, self.head, self.nxt, self.lo, self.inv, self.ncell,
                self.periodic, self.length)

    def add(self, x: np.ndarray, r: np.ndarray) -> None:
        """Particles that stay where they are (already in the simulation)."""
        _fill(np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(r, dtype=np.float64),
              *self._args())

    def place(self, cand: np.ndarray, rad: np.ndarray) -> np.ndarray:
        """``cand`` holds tries = len(cand) // len(rad) candidates per radius, particle after
        particle; returns (the number of the candidate each one took, -1 for none, and how many
        particles were tried: the pass stops at the first that found no room). NaN rows are
        never taken."""
        out = np.full(rad.shape[0], -1, dtype=np.int64)
        tried = _place(np.ascontiguousarray(cand, dtype=np.float64),
                       np.ascontiguousarray(rad, dtype=np.float64),
                       cand.shape[0] // max(rad.shape[0], 1), *self._args(), out)
        return out, tried
