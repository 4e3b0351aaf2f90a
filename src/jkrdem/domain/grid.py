"""The processor grid: which rank owns which slab of space (``processors``, ``balance``).

Space is cut along each axis into ``P`` slabs at fractional positions ``cuts`` (0 … 1 of the
box length, LAMMPS' xsplit/ysplit/zsplit), so a rank's subdomain is one brick of a Px×Py×Pz
grid; ``balance`` moves the cuts, never the grid. Every rank can tell the owner of any point
(:meth:`Grid.owner`), so particles migrate straight to their new rank in one exchange, and the
ranks that need a particle as a ghost are those whose brick lies within the ghost cutoff
(per axis, through the periodic images: :meth:`Grid.ghost_targets`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np

from ..core.errors import InputError
from . import kernels


def choose_shape(nranks: int, length, fixed=(None, None, None)) -> tuple[int, int, int]:
    """Px·Py·Pz = nranks with the least cut area per subdomain (LAMMPS' default ``processors *
    * *``); ``fixed``: the counts the user gave (None: free), as ``processors 2 * *``."""
    length = np.asarray(length, dtype=float)
    best, best_area = None, np.inf
    for px, py in product(range(1, nranks + 1), repeat=2):
        if nranks % (px * py):
            continue
        shape = (px, py, nranks // (px * py))
        if any(f is not None and f != s for f, s in zip(fixed, shape)):
            continue
        sub = length / np.array(shape)
        area = sub[0] * sub[1] + sub[1] * sub[2] + sub[0] * sub[2]
        if area < best_area * (1.0 - 1e-12):
            best, best_area = shape, area
    if best is None:
        given = " ".join("*" if f is None else str(f) for f in fixed)
        raise InputError(f"processors {given}: no grid of that shape has {nranks} ranks",
                         token=given, command="processors")
    return best


@dataclass
class Grid:
    """A Px×Py×Pz brick decomposition of the box ``lo``…``hi``; rank = ix + Px·(iy + Py·iz)."""
    shape: tuple[int, int, int]
    lo: np.ndarray
    hi: np.ndarray
    periodic: np.ndarray
    cuts: list = field(default_factory=list)

    def __post_init__(self):
        self.lo = np.asarray(self.lo, dtype=float).copy()
        self.hi = np.asarray(self.hi, dtype=float).copy()
        self.periodic = np.asarray(self.periodic, dtype=bool).copy()
        if not self.cuts:
            self.cuts = [np.linspace(0.0, 1.0, p + 1) for p in self.shape]

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))

    def coords(self, rank: int) -> tuple[int, int, int]:
        px, py, _ = self.shape
        return rank % px, (rank // px) % py, rank // (px * py)

    def brick(self, rank: int) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of ``rank``'s subdomain; a non-periodic axis' outer bricks reach to ±inf, so
        a particle outside a shrink-wrapped or fixed box still has an owner."""
        c = self.coords(rank)
        length = self.hi - self.lo
        lo = np.array([self.lo[a] + self.cuts[a][c[a]] * length[a] for a in range(3)])
        hi = np.array([self.lo[a] + self.cuts[a][c[a] + 1] * length[a] for a in range(3)])
        for a in range(3):
            if not self.periodic[a]:
                if c[a] == 0:
                    lo[a] = -np.inf
                if c[a] == self.shape[a] - 1:
                    hi[a] = np.inf
        return lo, hi

    def owner(self, x: np.ndarray) -> np.ndarray:
        """The rank owning each point of ``x`` (n, 3)."""
        a = self._kernel_arrays()
        return kernels.owners(np.ascontiguousarray(x), self.lo, a["length"], self.periodic,
                              a["cuts"], a["cut_start"], a["shape"])

    def ghost_targets(self, x: np.ndarray, me: int, cutoff: float) -> list[np.ndarray]:
        """For each rank, the rows of ``x`` (particles owned by ``me``) within ``cutoff`` of its
        brick along every axis, through periodic images (none for ``me`` itself: its own
        periodic neighbours are found by the list's minimum image)."""
        a = self._kernel_arrays()
        start, rows = kernels.ghost_rows(np.ascontiguousarray(x), a["brick_lo"], a["brick_hi"],
                                         a["length"], self.periodic, me, float(cutoff))
        return [rows[start[r]:start[r + 1]] for r in range(self.size)]

    def _kernel_arrays(self) -> dict[str, np.ndarray]:
        """The grid as the kernels take it, made again only when ``balance`` gave new cuts (a
        pour rebuilds every few steps: made each time, they cost ~0.1 ms a build)."""
        cached = getattr(self, "_cache", None)
        if cached is not None and all(c is k for c, k in zip(self.cuts, cached[0])):
            return cached[1]
        bricks = [self.brick(r) for r in range(self.size)]
        sizes = [c.size for c in self.cuts]
        arrays = {"cuts": np.concatenate(self.cuts).astype(np.float64),
                  "cut_start": np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
                  "shape": np.array(self.shape, dtype=np.int64),
                  "length": self.hi - self.lo,
                  "brick_lo": np.array([b[0] for b in bricks]),
                  "brick_hi": np.array([b[1] for b in bricks])}
        self._cache = (list(self.cuts), arrays)     # holds the cut arrays: ids stay unique
        return arrays

    def describe(self) -> str:
        return f"{self.shape[0]} x {self.shape[1]} x {self.shape[2]}"
