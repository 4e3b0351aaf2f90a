"""Size collections for the neighbour search and the cell grid of each (see ``cells.py``).

How particles are split (LAMMPS ``neighbor SKIN multi`` with ``neigh_modify collection/...``):

- ``auto`` (``neighbor SKIN bin``, and ``multi`` without a collection keyword): one collection
  while the largest radius is at most ``AUTO_RATIO`` times the smallest, else collections of radii
  within a factor ``CLASS_RATIO`` of each other, counted up from the smallest radius. LAMMPS
  ``multi`` without keywords makes one collection per atom type; for spheres the size is what
  decides the search cost, so jkrdem splits by size.
- ``interval`` (``collection/interval N d1 ... dN``): a particle belongs to the first collection
  whose bound is at least its diameter (LAMMPS' rule for finite-size particles).
- ``type`` (``collection/type N types1 ... typesN``): collections of atom types.

Collections are assigned anew at every build, so inserted particles of a new size find theirs.
Empty collections are dropped and the rest ordered by their largest radius: a particle searches
its own and the larger collections only.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError, SimulationError

AUTO_RATIO = 2.0      # r_max / r_min above which ``auto`` splits the particles
CLASS_RATIO = 2.0     # radius range of one automatic collection
MAX_CELLS = 4_000_000  # all grids together; beyond this they are coarsened (a tall, empty box)
SPARSE, CROWDED = 0.3, 4.0   # particles per visited cell outside which a grid is resized


@dataclass
class CollectionSpec:
    """How particles are split into collections (validated when set)."""
    mode: str = "auto"                       # auto | interval | type
    bounds: tuple[float, ...] = ()           # interval: diameter bounds, ascending
    type_sets: tuple[tuple[int, ...], ...] = ()   # type: atom types of each collection

    @classmethod
    def interval(cls, diameters) -> "CollectionSpec":
        d = tuple(float(v) for v in diameters)
        if not d or any(not math.isfinite(v) or v <= 0 for v in d):
            raise InputError("collection/interval bounds must be positive diameters")
        if any(b <= a for a, b in zip(d, d[1:])):
            raise InputError(f"collection/interval bounds must increase, got {list(d)}")
        return cls("interval", bounds=d)

    @classmethod
    def types(cls, type_sets) -> "CollectionSpec":
        sets = tuple(tuple(int(t) for t in s) for s in type_sets)
        seen = [t for s in sets for t in s]
        if len(seen) != len(set(seen)):
            raise InputError("collection/type: an atom type is in more than one collection")
        return cls("type", type_sets=sets)

    def assign(self, radius: np.ndarray, ptype: np.ndarray) -> np.ndarray:
        """Collection index of every particle (not yet compacted)."""
        n = radius.shape[0]
        if n == 0:
            return np.zeros(0, dtype=np.int64)
        if self.mode == "interval":
            coll = np.searchsorted(np.asarray(self.bounds), 2.0 * radius, side="left")
            bad = coll >= len(self.bounds)
            if bad.any():
                raise InputError(
                    f"a particle of diameter {2.0 * float(radius[bad].max()):g} is larger than "
                    f"the largest neigh_modify collection/interval bound {self.bounds[-1]:g}")
            return coll.astype(np.int64)
        if self.mode == "type":
            table = np.full(int(ptype.max()) + 1, -1, dtype=np.int64)
            for k, types in enumerate(self.type_sets):
                for t in types:
                    if t < table.shape[0]:
                        table[t] = k
            coll = table[ptype]
            if np.any(coll < 0):
                missing = sorted(set(ptype[coll < 0].tolist()))
                raise InputError(f"neigh_modify collection/type: atom type(s) {missing} are in "
                                 "no collection")
            return coll
        r_min, r_max = float(radius.min()), float(radius.max())
        if r_max <= AUTO_RATIO * r_min:
            return np.zeros(n, dtype=np.int64)
        k = np.floor(np.log(radius / r_min) / math.log(CLASS_RATIO)).astype(np.int64)
        return np.maximum(k, 0)


@dataclass
class Grids:
    """The collections of one build: per particle ``coll``; per collection its largest radius,
    cell counts and inverse cell sizes; ``offset`` numbers the cells of all grids in turn."""
    coll: np.ndarray
    rmax: np.ndarray
    lo: np.ndarray
    ncell: np.ndarray          # (ncoll, 3) int64
    inv_size: np.ndarray       # (ncoll, 3)
    offset: np.ndarray         # (ncoll + 1,) int64
    size: np.ndarray = field(default=None)   # (ncoll,) cell edge
    key: tuple | None = None   # what a one-collection grid was made from (``make_grids``)

    @property
    def count(self) -> int:
        return int(self.rmax.shape[0])

    @property
    def total_cells(self) -> int:
        return int(self.offset[-1])

    def describe(self) -> str:
        if self.count == 1:
            return "one cell grid"
        return (f"{self.count} size collections (largest radii "
                + ", ".join(f"{r:.3g}" for r in self.rmax) + "), one cell grid each, "
                "as LAMMPS neighbor multi")


def make_grids(spec: CollectionSpec, radius: np.ndarray, ptype: np.ndarray, lo: np.ndarray,
               length: np.ndarray, extra: float, cell_factor=None, previous=None) -> Grids:
    """Collections of the particles and a grid per collection with cells of edge
    ``cell_factor[c]`` × (2 r_max + extra) of that collection (1 where not given).
    ``previous``: the last build's grids, returned again when nothing they depend on changed
    (one collection of the same particles in the same box)."""
    n = radius.shape[0]
    if spec.mode == "auto" and n:
        r_max = float(radius.max())
        if r_max <= AUTO_RATIO * float(radius.min()):
            # one collection: the common monodisperse case, without the per-particle arrays
            key = (n, r_max, tuple(np.asarray(lo, dtype=float).tolist()),
                   tuple(np.asarray(length, dtype=float).tolist()), float(extra),
                   None if cell_factor is None else tuple(float(f) for f in cell_factor))
            if previous is not None and previous.key == key:
                return previous
            grids = _grids(np.zeros(n, dtype=np.int64), np.array([r_max]), lo, length, extra,
                           cell_factor)
            grids.key = key
            return grids
    raw = spec.assign(radius, ptype)
    if n == 0 or not raw.any():
        rmax = np.array([float(radius.max()) if n else 0.0])
        coll = np.zeros(n, dtype=np.int64)
    else:
        used = np.unique(raw)
        rmax_used = np.array([float(radius[raw == c].max()) for c in used]) if used.size > 1 \
            else np.array([float(radius.max())])
        order = np.argsort(rmax_used, kind="stable")
        remap = np.empty(int(used.max()) + 1, dtype=np.int64)
        remap[used[order]] = np.arange(used.size)
        coll = remap[raw]
        rmax = rmax_used[order]
    return _grids(coll, rmax, lo, length, extra, cell_factor)


def _grids(coll, rmax, lo, length, extra, cell_factor) -> Grids:
    factor = (tuple(float(f) for f in cell_factor)
              if cell_factor is not None and len(cell_factor) == rmax.shape[0]
              else (1.0,) * rmax.shape[0])
    ncell, inv_size, offset, size = _grid_shapes(tuple(rmax.tolist()), factor, float(extra),
                                                 tuple(np.asarray(length, dtype=float).tolist()))
    return Grids(np.ascontiguousarray(coll, dtype=np.int64), rmax, np.asarray(lo, dtype=np.float64),
                 ncell, inv_size, offset, size)


@functools.lru_cache(maxsize=64)
def _grid_shapes(rmax, factor, extra, length):
    """Cell counts, inverse cell sizes, cell numbering offsets and cell edges of the grids
    (cached: between builds they rarely change, and numpy on tiny arrays is slow; callers
    must not write into them)."""
    rmax, factor, length = np.array(rmax), np.array(factor), np.array(length)
    if not (np.isfinite(length).all() and length.max() <= 1e100):
        # a shrink-wrapped box that followed particles thrown to ~1e300 (a blow-up)
        raise SimulationError(f"the box has grown to {length.max():g} along an axis: particles "
                              "flew off; likely cause: the time step or a force (gravity) is "
                              "far too large")
    # start near the size the cell budget allows: from the contact size, a huge box would
    # take thousands of coarsening rounds
    size = np.maximum(factor * (2.0 * rmax + extra),
                      float(np.prod(length)) ** (1.0 / 3.0) / MAX_CELLS ** (1.0 / 3.0) / 2.0)
    size = np.maximum(size, 1e-300)
    while True:
        per_axis = np.maximum(1.0, np.floor(length[None, :] / size[:, None]))
        # counted in floating point: a box of kilometres over millimetre cells overflows int64
        if np.prod(per_axis, axis=1).sum() <= MAX_CELLS:
            ncell = per_axis.astype(np.int64)
            cells = np.prod(ncell, axis=1)
            break
        size = size * 1.26
    inv_size = ncell / length[None, :]
    offset = np.zeros(rmax.shape[0] + 1, dtype=np.int64)
    np.cumsum(cells, out=offset[1:])
    return ncell, inv_size, offset, size


def adapt_cell_factors(factors: np.ndarray, stats: np.ndarray) -> np.ndarray:
    """Cell sizes for the next build from what this one's scan saw: a grid whose visited cells
    held fewer than ``SPARSE`` particles on average pays for empty cells (dilute flow, a
    collection of a few large spheres): its cells double; one above ``CROWDED`` tests too many
    far pairs: they halve (down to half the cutoff, LAMMPS' default bin size)."""
    out = []
    for f, (visits, tests) in zip(factors.tolist(), stats.tolist()):
        per_cell = tests / max(visits, 1)
        if visits > 0 and per_cell < SPARSE:
            f *= 2.0
        elif per_cell > CROWDED:
            f = max(0.5, 0.5 * f)
        out.append(min(f, 1024.0))
    return np.array(out)
