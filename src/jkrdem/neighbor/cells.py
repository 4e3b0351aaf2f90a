"""Cell grids and the half Verlet list built from them (numba, one pass, O(N)).

Particles are split into size *collections* (``collections.py``); each collection has its own
cell grid, sized by its own largest particle, so a small sphere never scans cells sized for the
largest one (the multi-collection idea of LAMMPS ``neighbor multi``, Shire, Hanley & Stratford,
Comp. Part. Mech. 2021). One collection is the classic single grid.

The cells of all grids are numbered collection by collection and the particles counting-sorted
by that number (``members``; ``pos`` is each particle's place in it). A pair is listed once,
under the particle that comes first in ``members``: so a particle scans only its own and the
larger collections, skips cells numbered below its own, and in its own cell only the members
after it. That is the half stencil, for any grid shape and with periodic wrap-around.

Each particle scans the cells that the box ``x ± (r_i + r_max(b) + extra)`` overlaps in the grid
of collection ``b`` — 1 to 3 cells per axis — and the per-thread chunks write their entries in
one pass into regions sized from the previous build (a region that overflows is rescanned with
its exact size, which the first pass counted). The list is CSR by row ``i`` with the periodic
image that brings ``j`` next to ``i`` encoded as 0..26 (see ``image_shifts``).
"""
import functools
import math

import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def _cell_coord(v, lo, inv_size, n):
    c = int(math.floor((v - lo) * inv_size))
    if c < 0:
        return 0
    if c >= n:
        return n - 1
    return c


@njit(cache=True, parallel=True)
def global_cells(x, coll, lo, inv_size, ncell, offset):
    """Global cell number of every particle in its collection's grid (positions outside a grid
    are clamped to its edge cells)."""
    out = np.empty(x.shape[0], dtype=np.int64)
    for i in prange(x.shape[0]):
        b = coll[i]
        cx = _cell_coord(x[i, 0], lo[0], inv_size[b, 0], ncell[b, 0])
        cy = _cell_coord(x[i, 1], lo[1], inv_size[b, 1], ncell[b, 1])
        cz = _cell_coord(x[i, 2], lo[2], inv_size[b, 2], ncell[b, 2])
        out[i] = offset[b] + (cz * ncell[b, 1] + cy) * ncell[b, 0] + cx
    return out


@njit(cache=True)
def counting_sort(cell, ncells):
    """(cell_start[ncells + 1], members, pos): particles ordered by cell, stable, O(N + cells)."""
    n = cell.shape[0]
    cell_start = np.zeros(ncells + 1, dtype=np.int64)
    for i in range(n):
        cell_start[cell[i] + 1] += 1
    for c in range(ncells):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    members = np.empty(n, dtype=np.int64)
    pos = np.empty(n, dtype=np.int64)
    for i in range(n):
        p = fill[cell[i]]
        members[p] = i
        pos[i] = p
        fill[cell[i]] = p + 1
    return cell_start, members, pos


def finest_cell_order(x, grids):
    """The row order that sorts ``x`` by cell of the finest grid of ``grids`` (stable within a
    cell; positions outside the grid count in its edge cells): neighbours close in memory."""
    fine = global_cells(x, np.zeros(x.shape[0], dtype=np.int64), grids.lo, grids.inv_size[:1],
                        grids.ncell[:1], grids.offset[:2])
    return counting_sort(fine, int(grids.offset[1]))[1]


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


_CODES = np.array([[sx, sy, sz] for sx in (-1, 0, 1) for sy in (-1, 0, 1) for sz in (-1, 0, 1)],
                  dtype=np.float64)


def image_shifts(length, periodic):
    """Shift vector for each image code (sx+1)*9 + (sy+1)*3 + (sz+1)."""
    return _image_shifts(tuple((np.asarray(length, dtype=np.float64) * periodic).tolist())).copy()


@functools.lru_cache(maxsize=16)
def _image_shifts(period):
    return _CODES * np.array(period)


@njit(cache=True, inline="always")
def _cell_range(v, cut, lo, inv_size, n, periodic):
    """First and last (unwrapped) cell along one axis that [v - cut, v + cut] overlaps; on a
    periodic axis a range as long as the grid becomes the whole grid, visited once."""
    a = int(math.floor((v - cut - lo) * inv_size))
    b = int(math.floor((v + cut - lo) * inv_size))
    if periodic:
        if b - a + 1 >= n:
            return 0, n - 1
        return a, b
    return max(0, min(a, n - 1)), max(0, min(b, n - 1))


@njit(cache=True, inline="always")
def _wrap(c, n):
    """c mod n for c in [-n, 2n) without a division (ranges reach one cell beyond the grid)."""
    if c < 0:
        return c + n
    if c >= n:
        return c - n
    return c


@njit(cache=True, inline="always")
def _min_image(d, half, length, code, step):
    if d > half:
        return d - length, code - step
    if d < -half:
        return d + length, code + step
    return d, code


@njit(cache=True)
def _scan_rows(r0, r1, x, radius, coll, rmax, extra, lo, inv_size, ncell, offset, cell_start,
               members, pos, periodic, length, counts, out_j, out_image, k, end, stats):
    """Entries of rows r0..r1-1 written from ``k`` on (only while below ``end``; counted
    always). Returns the position after the last entry counted. ``stats[b]`` counts the cells
    visited and the particles tested in the grid of collection ``b`` (how well its cell size
    fits the local density).

    The cells of one grid row that a particle overlaps are consecutive in the numbering, so
    their members are one stretch of ``members`` (up to three where the row wraps around a
    periodic axis: each stretch then has one image shift). In its own collection a particle
    only takes members after itself (``pos``): those are the ones in higher-numbered cells and
    after it in its own, the half stencil. Where a grid is too short along a periodic axis for
    one image per stretch, every pair takes the nearest image instead."""
    ncoll = rmax.shape[0]
    half0, half1, half2 = 0.5 * length[0], 0.5 * length[1], 0.5 * length[2]
    seg_first = np.empty(3, dtype=np.int64)
    seg_len = np.empty(3, dtype=np.int64)
    seg_code = np.empty(3, dtype=np.int64)
    seg_shift = np.empty(3)
    # nearest image per pair in a grid shorter along a periodic axis than the reach of a
    # range plus two cells: one cell could then hold both images of a neighbour
    nearest = np.zeros(ncoll, dtype=np.bool_)
    for b in range(ncoll):
        c_lim = 2.0 * (2.0 * rmax[b] + extra) * 1.01
        for d in range(3):
            if periodic[d] and length[d] <= c_lim + 2.0 * length[d] / ncell[b, d]:
                nearest[b] = True
    for i in range(r0, r1):
        xi0, xi1, xi2 = x[i, 0], x[i, 1], x[i, 2]
        ri = radius[i]
        a = coll[i]
        first_in_own = pos[i] + 1
        start_k = k
        for b in range(a, ncoll):
            cut = ri + rmax[b] + extra
            nx, ny, nz = ncell[b, 0], ncell[b, 1], ncell[b, 2]
            x0, x1 = _cell_range(xi0, cut, lo[0], inv_size[b, 0], nx, periodic[0])
            y0, y1 = _cell_range(xi1, cut, lo[1], inv_size[b, 1], ny, periodic[1])
            z0, z1 = _cell_range(xi2, cut, lo[2], inv_size[b, 2], nz, periodic[2])
            own = -1
            if b == a:
                own = offset[a] + ((_cell_coord(xi2, lo[2], inv_size[a, 2], nz) * ny
                                    + _cell_coord(xi1, lo[1], inv_size[a, 1], ny)) * nx
                                   + _cell_coord(xi0, lo[0], inv_size[a, 0], nx))
            # the stretches of a row: cells x0..-1 (wrapped from the far end), 0..nx-1 and
            # nx..x1 (wrapped from the near end); the same for every row
            nseg = 0
            for part in range(3):
                if part == 0:
                    s0, s1, code_x, shift = x0, min(x1, -1), 9, length[0]
                elif part == 1:
                    s0, s1, code_x, shift = max(x0, 0), min(x1, nx - 1), 0, 0.0
                else:
                    s0, s1, code_x, shift = max(x0, nx), x1, -9, -length[0]
                if s0 <= s1:
                    seg_first[nseg] = _wrap(s0, nx)
                    seg_len[nseg] = s1 - s0
                    seg_code[nseg] = code_x
                    seg_shift[nseg] = shift
                    nseg += 1
            for cz in range(z0, z1 + 1):
                z = _wrap(cz, nz)
                code_z = 1 if cz < 0 else (-1 if cz >= nz else 0)
                sh2 = length[2] if cz < 0 else (-length[2] if cz >= nz else 0.0)
                for cy in range(y0, y1 + 1):
                    row = offset[b] + (z * ny + _wrap(cy, ny)) * nx
                    code_y = 3 if cy < 0 else (-3 if cy >= ny else 0)
                    sh1 = length[1] if cy < 0 else (-length[1] if cy >= ny else 0.0)
                    for sg in range(nseg):
                        code_x = seg_code[sg]
                        g0 = row + seg_first[sg]
                        g1 = g0 + seg_len[sg]
                        if b == a:
                            if g1 < own:
                                continue
                            stats[b, 0] += g1 - max(g0, own) + 1
                        else:
                            stats[b, 0] += g1 - g0 + 1
                        p0 = cell_start[g0]
                        p1 = cell_start[g1 + 1]
                        if b == a and p0 < first_in_own:
                            p0 = first_in_own
                        if p1 <= p0:
                            continue
                        stats[b, 1] += p1 - p0
                        code = 13 + code_x + code_y + code_z
                        sh0 = seg_shift[sg]
                        if nearest[b]:
                            for p in range(p0, p1):
                                j = members[p]
                                d0 = xi0 - x[j, 0]
                                d1 = xi1 - x[j, 1]
                                d2 = xi2 - x[j, 2]
                                cj = 13
                                if periodic[0]:
                                    d0, cj = _min_image(d0, half0, length[0], cj, 9)
                                if periodic[1]:
                                    d1, cj = _min_image(d1, half1, length[1], cj, 3)
                                if periodic[2]:
                                    d2, cj = _min_image(d2, half2, length[2], cj, 1)
                                c = ri + radius[j] + extra
                                if d0 * d0 + d1 * d1 + d2 * d2 < c * c:
                                    if k < end:
                                        out_j[k] = j
                                        out_image[k] = cj
                                    k += 1
                        else:
                            for p in range(p0, p1):
                                j = members[p]
                                d0 = xi0 - x[j, 0]
                                d1 = xi1 - x[j, 1]
                                d2 = xi2 - x[j, 2]
                                if code != 13:
                                    d0 += sh0
                                    d1 += sh1
                                    d2 += sh2
                                c = ri + radius[j] + extra
                                if d0 * d0 + d1 * d1 + d2 * d2 < c * c:
                                    if k < end:
                                        out_j[k] = j
                                        out_image[k] = code
                                    k += 1
        counts[i] = k - start_k
    return k


@njit(cache=True, parallel=True)
def _scan_chunks(todo, bounds, base, cap, x, radius, coll, rmax, extra, lo, inv_size, ncell,
                 offset, cell_start, members, pos, periodic, length, counts, out_j, out_image,
                 used, stats, nthreads):
    # chunks dealt out to the threads in turn: rows are sorted in space and the dense part of
    # a system (a heap, a bed under a falling cloud) is one contiguous stretch of them
    nthreads = max(1, min(nthreads, todo.shape[0]))
    for t in prange(nthreads):
        for m in range(t, todo.shape[0], nthreads):
            ch = todo[m]
            # counted in a chunk-local array: neighbouring chunks' rows of ``stats`` share a
            # cache line, and counting there on every cell visit stalled both threads
            local = np.zeros((rmax.shape[0], 2), dtype=np.int64)
            k = _scan_rows(bounds[ch], bounds[ch + 1], x, radius, coll, rmax, extra, lo,
                           inv_size, ncell, offset, cell_start, members, pos, periodic, length,
                           counts, out_j, out_image, base[ch], base[ch] + cap[ch], local)
            for b in range(rmax.shape[0]):
                stats[ch, b, 0] = local[b, 0]
                stats[ch, b, 1] = local[b, 1]
            used[ch] = k - base[ch]


@njit(cache=True, parallel=True)
def _compact(bounds, base, used, start, buf_j, buf_image, second, base2, buf2_j, buf2_image,
             nl_j, nl_image):
    for ch in prange(bounds.shape[0] - 1):
        dst = start[bounds[ch]]
        if second[ch]:
            src = base2[ch]
            for m in range(used[ch]):
                nl_j[dst + m] = buf2_j[src + m]
                nl_image[dst + m] = buf2_image[src + m]
        else:
            src = base[ch]
            for m in range(used[ch]):
                nl_j[dst + m] = buf_j[src + m]
                nl_image[dst + m] = buf_image[src + m]


def build_half_list(x, radius, grids, periodic, length, extra, nchunks, per_row_guess,
                    nthreads=1, previous_start=None):
    """CSR half list (start, j, image) of pairs closer than r_i + r_j + extra, and per
    collection the cells visited and particles tested in its grid (ncoll, 2).

    ``grids``: the :class:`~jkrdem.neighbor.collections.Grids` of the particles; the chunks'
    regions are sized from ``previous_start`` (the last list's, when the rows are the same
    particles) or else from ``per_row_guess`` entries per row, so that one pass fits;
    ``nthreads``: threads the chunks are dealt out to."""
    prev = np.zeros(0, dtype=np.int64) if previous_start is None else previous_start
    return _build(x, radius, grids.coll, grids.rmax, float(extra), grids.lo, grids.inv_size,
                  grids.ncell, grids.offset, np.ascontiguousarray(periodic, dtype=np.bool_),
                  np.ascontiguousarray(length, dtype=np.float64), max(1, int(nchunks)),
                  float(per_row_guess), max(1, int(nthreads)), prev)


@njit(cache=True)
def _build(x, radius, coll, rmax, extra, lo, inv_size, ncell, offset, periodic, length,
           nchunks, per_row_guess, nthreads, prev):
    """Bin (counting sort by cell), scan in one pass into per-chunk regions (a chunk whose
    region overflowed is scanned again into a region of the size it counted), compact to CSR."""
    n = x.shape[0]
    gcell = global_cells(x, coll, lo, inv_size, ncell, offset)
    cell_start, members, pos = counting_sort(gcell, offset[-1])
    nchunks = max(1, min(nchunks, n))
    bounds = np.empty(nchunks + 1, dtype=np.int64)
    for ch in range(nchunks + 1):
        bounds[ch] = (ch * n) // nchunks
    cap = np.empty(nchunks, dtype=np.int64)
    base = np.empty(nchunks, dtype=np.int64)
    total = 0
    for ch in range(nchunks):
        if prev.shape[0] == n + 1:
            expected = prev[bounds[ch + 1]] - prev[bounds[ch]]
        else:
            expected = (bounds[ch + 1] - bounds[ch]) * per_row_guess
        cap[ch] = int(1.2 * expected) + 64
        base[ch] = total
        total += cap[ch]
    counts = np.zeros(n, dtype=np.int64)
    used = np.zeros(nchunks, dtype=np.int64)
    stats = np.zeros((nchunks, rmax.shape[0], 2), dtype=np.int64)
    buf_j = np.empty(total, dtype=np.int32)
    buf_image = np.empty(total, dtype=np.int8)
    _scan_chunks(np.arange(nchunks), bounds, base, cap, x, radius, coll, rmax, extra, lo,
                 inv_size, ncell, offset, cell_start, members, pos, periodic, length, counts,
                 buf_j, buf_image, used, stats, nthreads)
    second = used > cap
    base2 = np.zeros(nchunks, dtype=np.int64)
    total2 = 0
    for ch in range(nchunks):
        if second[ch]:
            base2[ch] = total2
            total2 += used[ch]      # the first pass counted it exactly
    buf2_j = np.empty(total2, dtype=np.int32)
    buf2_image = np.empty(total2, dtype=np.int8)
    if total2:
        _scan_chunks(np.flatnonzero(second), bounds, base2, used.copy(), x, radius, coll, rmax,
                     extra, lo, inv_size, ncell, offset, cell_start, members, pos, periodic,
                     length, counts, buf2_j, buf2_image, used, stats, nthreads)
    start = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        start[i + 1] = start[i] + counts[i]
    nl_j = np.empty(start[n], dtype=np.int32)
    nl_image = np.empty(start[n], dtype=np.int8)
    _compact(bounds, base, used, start, buf_j, buf_image, second, base2, buf2_j, buf2_image,
             nl_j, nl_image)
    return start, nl_j, nl_image, stats.sum(axis=0)


@njit(cache=True, inline="always")
def must_rebuild(dmax_sq, spread_sq, skin_sq, relative):
    """Whether a pair may have closed in by more than the skin since the last build, from the
    largest displacement |u|max (LAMMPS: 2|u|max > skin, two particles moving straight at each
    other) and, with ``relative``, also from the box of all displacement vectors: any two lie
    in it, so |u_i − u_j| is at most its diagonal. A cloud falling as one or a bed sliding as
    one moves far without its pairs closing in: the tighter of the two bounds decides."""
    bound = 4.0 * dmax_sq
    if relative and spread_sq < bound:
        bound = spread_sq
    return bound > skin_sq


@njit(cache=True, inline="always")
def must_rebuild_from(stats, skin_sq, relative):
    """``must_rebuild`` from :func:`displacement_stats` (or their reduction over MPI ranks)."""
    spread = 0.0
    if stats[4] >= stats[1]:        # some displacement: else the box is empty
        spread = ((stats[4] - stats[1]) ** 2 + (stats[5] - stats[2]) ** 2
                  + (stats[6] - stats[3]) ** 2)
    return must_rebuild(stats[0], spread, skin_sq, relative)


@njit(cache=True, parallel=True)
def displacement_stats(x, x_ref):
    """|u|²max and the box of the displacements u = x − x_ref (min x, y, z, max x, y, z), as
    the drift's ``initial_integrate_check`` writes them."""
    dmax = 0.0
    l0 = l1 = l2 = np.inf
    h0 = h1 = h2 = -np.inf
    for i in prange(x.shape[0]):
        d0 = x[i, 0] - x_ref[i, 0]
        d1 = x[i, 1] - x_ref[i, 1]
        d2 = x[i, 2] - x_ref[i, 2]
        dmax = max(dmax, d0 * d0 + d1 * d1 + d2 * d2)
        l0 = min(l0, d0)
        l1 = min(l1, d1)
        l2 = min(l2, d2)
        h0 = max(h0, d0)
        h1 = max(h1, d1)
        h2 = max(h2, d2)
    return np.array([dmax, l0, l1, l2, h0, h1, h2])


@njit(cache=True)
def displacement_check(x, x_ref, skin_sq, relative):
    """``must_rebuild`` for the displacements since ``x_ref`` (when the drift did not test
    them already)."""
    return must_rebuild_from(displacement_stats(x, x_ref), skin_sq, relative)
