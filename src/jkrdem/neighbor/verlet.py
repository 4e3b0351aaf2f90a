"""Verlet neighbour list with a skin over a cell grid, rebuilt only when some particle has
moved more than half the skin; contact history is carried across every rebuild by id."""
from __future__ import annotations

import numpy as np

from ..contact.history import FLIP_ON_SWAP, HIST_LEN
from ..core.box import Box
from ..core.errors import InputError, SimulationError
from ..core.state import ParticleState
from . import carry, cells

_MAX_CELLS = 4_000_000   # beyond this the grid is coarsened (a tall, nearly empty box)


class NeighborList:
    """Half list of pairs closer than r_i + r_j + reach + skin.

    ``reach`` is how far beyond touch a contact may persist (the largest JKR break distance);
    it must be set before a build. ``hist`` holds one history row per list entry.
    ``every``/``delay``/``check`` are LAMMPS' ``neigh_modify``: consider a rebuild every N steps
    and not before ``delay`` steps since the last one, and with ``check`` only if some particle
    moved more than skin/2.
    """

    def __init__(self, skin: float, hist_len: int = HIST_LEN):
        if skin < 0:
            raise InputError(f"neighbor skin must be >= 0, got {skin}")
        self.skin = float(skin)
        self.reach = 0.0
        self.hist_len = hist_len
        self.flip = np.zeros(hist_len, dtype=np.bool_)
        k = min(FLIP_ON_SWAP.size, self.flip.size)
        self.flip[:k] = FLIP_ON_SWAP[:k]
        self.start = np.zeros(1, dtype=np.int64)
        self.j = np.zeros(0, dtype=np.int32)
        self.image = np.zeros(0, dtype=np.int8)
        self.hist = np.zeros((0, hist_len))
        self.shifts = np.zeros((27, 3))
        self.x_ref = np.zeros((0, 3))
        self.every = 1
        self.delay = 0
        self.check = True
        self.builds = 0
        self._steps_since_build = 0
        self._layout_built = -1

    @property
    def n_pairs(self) -> int:
        return int(self.start[-1])

    def force_rebuild(self) -> None:
        """Rebuild at the next check whatever the displacements (particle sizes changed)."""
        self._forced = True

    def needs_rebuild(self, state: ParticleState) -> bool:
        """Called once per step, after the drift."""
        if state.layout_version != self._layout_built or getattr(self, "_forced", False):
            self._forced = False
            return True   # rows were added, removed or reordered: indices are stale
        self._steps_since_build += 1
        if self._steps_since_build < self.delay or self._steps_since_build % self.every:
            return False
        if not self.check:
            return True
        return bool(cells.moved_beyond(state.x, self.x_ref, 0.5 * self.skin))

    def build(self, state: ParticleState, box: Box) -> None:
        """Wrap, spatially sort, rebuild the list and carry the history over."""
        n = state.n
        old = self._collect_by_saved_ids()
        periodic = box.periodic
        cells.wrap_periodic(state.x, state.image, box.lo, box.length, periodic)
        box.shrink_wrap(state.x, state.radius)
        rmax = float(state.radius.max()) if n else 0.0
        extra = self.reach + self.skin
        cutoff = 2.0 * rmax + extra
        self._check_periodic_size(box, periodic, cutoff)
        lo, ncell, inv_size = self._grid(box, cutoff)
        cell = cells.cell_of(state.x, lo, inv_size, ncell)
        order = np.argsort(cell, kind="stable")
        state.permute(order)
        cell = cell[order]
        cell_start = np.searchsorted(cell, np.arange(int(np.prod(ncell)) + 1)).astype(np.int64)
        self.start, self.j, self.image = cells.build_half_list(
            state.x, state.radius, cell, cell_start, ncell, periodic, box.length, extra)
        self.hist = np.zeros((self.n_pairs, self.hist_len))
        keys, rows, low_first = old
        found = carry.restore(self.start, self.j, state.id, keys, rows, low_first, self.flip,
                              self.hist)
        if found != keys.shape[0]:
            raise SimulationError(
                f"{keys.shape[0] - found} contacts lost their history at a neighbour rebuild "
                "(a pair moved beyond the list cutoff within one rebuild interval); "
                "the time step is probably too large or the skin too small")
        self.shifts = cells.image_shifts(box.length, periodic)
        self.x_ref = state.x.copy()
        self._layout_built = state.layout_version
        self._saved_ids = state.id.copy()
        self._steps_since_build = 0
        self.builds += 1

    def _collect_by_saved_ids(self):
        """Active contacts of the current list, named by the ids saved at its build (rows may
        have been appended or removed since, ids stay)."""
        if self._layout_built < 0 or self.n_pairs == 0:
            return (np.zeros(0, dtype=np.int64), np.zeros((0, self.hist_len)),
                    np.zeros(0, dtype=np.bool_))
        return carry.collect(self.start, self.j, self._saved_ids, self.hist)

    @staticmethod
    def _check_periodic_size(box: Box, periodic: np.ndarray, cutoff: float) -> None:
        for ax in np.flatnonzero(periodic):
            if box.length[ax] < 2.0 * cutoff:
                raise InputError(
                    f"periodic box length {box.length[ax]:g} along {'xyz'[ax]} is shorter than twice "
                    f"the neighbour cutoff {cutoff:g} (largest diameter + skin + JKR reach); "
                    "enlarge the box or reduce the skin")

    @staticmethod
    def _grid(box: Box, cutoff: float):
        length = box.length
        size = max(cutoff, 1e-300)
        ncell = np.maximum(1, np.floor(length / size)).astype(np.int64)
        while np.prod(ncell) > _MAX_CELLS:
            size *= 1.26
            ncell = np.maximum(1, np.floor(length / size)).astype(np.int64)
        inv_size = ncell / length
        return box.lo.copy(), ncell, inv_size
