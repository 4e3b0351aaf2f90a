"""Verlet neighbour list with a skin over a cell grid, rebuilt only when some particle has
moved more than half the skin; contact history is carried across every rebuild by id."""
from __future__ import annotations

import numba
import numpy as np

from ..contact.history import ACTIVE, BOND, FLIP_ON_SWAP, HIST_LEN
from ..core.box import Box
from ..core.errors import InputError, SimulationError
from ..core.state import ParticleState
from . import carry, cells
from . import owned as owned_rows
from .collections import CollectionSpec, Grids, adapt_cell_factors, make_grids

SORT_EVERY = 1000        # steps between spatial sorts of the particles (LAMMPS atom_modify sort)
_CHUNKS_PER_THREAD = 8   # list-build chunks dealt out to each thread in turn (load balance)


class NeighborList:
    """Half list of pairs closer than r_i + r_j + reach + skin.

    ``reach`` is how far beyond touch a contact may persist (the largest JKR break distance);
    it must be set before a build. ``hist`` holds one history row per list entry.
    ``every``/``delay``/``check`` are LAMMPS' ``neigh_modify``: consider a rebuild every N steps
    and not before ``delay`` steps since the last one, and with ``check`` only if some particle
    moved more than skin/2 — or, tighter, only when two particles may have closed in by more
    than the skin (``cells.must_rebuild``). ``collections`` says how particles are split into size
    collections (``collections.py``); ``sort_every`` how many steps pass between spatial sorts of
    the particle arrays (0: never; LAMMPS ``atom_modify sort``), done at the next build after.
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
        self.collections = CollectionSpec()
        self.style = "bin"
        self.sort_every = SORT_EVERY
        self.grids: Grids | None = None
        self._cell_factor = np.ones(0)   # cell edge / cutoff per collection, adapted per build
        # entries per row the last scan found, ghost rows' pairs included (the next scan's
        # regions are sized from it: sized from the list kept, a rank whose ghosts are a dense
        # bed under its dilute cloud overflowed them at every build and scanned twice)
        self._scanned_per_row = 8.0
        self._steps_since_build = 0
        self._steps_since_sort = -1     # -1: never sorted, so the first build sorts
        # rebuild on the relative displacement bound too (cells.must_rebuild): ``relative`` is
        # set per run, False while some fix relies on each particle staying within skin/2 of
        # its place at the last build or with ``relative_check`` False (LAMMPS' schedule)
        self.relative_check = True
        self.relative = True
        self._layout_built = -1
        self._period = None             # (box lengths, periodic axes) of ``shifts``

    @property
    def n_pairs(self) -> int:
        return int(self.start[-1])

    def fit_history(self, width: int) -> None:
        """Make the history rows ``width`` columns wide (``contact.history.row_length`` of the
        pair model), keeping the columns both widths share: a plain model keeps its narrow
        rows, and a list read from a restart of another width is brought to the model's."""
        old = self.hist
        if old.shape[1] != width:
            new = np.zeros((old.shape[0], width))
            keep = min(width, old.shape[1])
            new[:, :keep] = old[:, :keep]
            self.hist = new
        self.hist_len = width
        self.flip = FLIP_ON_SWAP[:width].copy()

    def describes(self, state: ParticleState) -> bool:
        """Whether the list is one of ``state``'s rows now (none added, removed or reordered
        since its build): kernels that read it outside a run must not read a stale one."""
        return self._layout_built == state.layout_version and self.start.shape[0] == state.n + 1

    def forget(self, ids: np.ndarray) -> None:
        """End every contact and bond of the particles ``ids`` (they are being deleted), so
        that the next build carries only the survivors' history."""
        saved = getattr(self, "_saved_ids", None)
        if saved is None or self.n_pairs == 0:
            return
        dead = np.isin(saved, ids)
        owner = np.repeat(np.arange(saved.shape[0]), np.diff(self.start))
        self.hist[dead[owner] | dead[self.j]] = 0.0

    def renumbered(self, old_ids: np.ndarray) -> None:
        """The particles were renumbered (old id ``old_ids[k]`` is now ``k + 1``): the ids the
        list recorded at its build follow, so that contacts are carried by the new ids."""
        saved = getattr(self, "_saved_ids", None)
        if saved is None:
            return
        if old_ids.size == 0:
            self._saved_ids = np.zeros_like(saved)
            return
        at = np.minimum(np.searchsorted(old_ids, saved), old_ids.size - 1)
        self._saved_ids = np.where(old_ids[at] == saved, at + 1, 0).astype(np.int64)

    def force_rebuild(self) -> None:
        """Rebuild at the next check whatever the displacements (particle sizes changed)."""
        self._forced = True

    def needs_rebuild(self, state: ParticleState, moved: bool | None = None) -> bool:
        """Called once per step, after the drift; ``moved``: the displacement test, when the
        drift did it already (``integrate/plan.py``)."""
        must, test = self.rebuild_due(state)
        if must or not test:
            return must
        if moved is not None:
            return bool(moved)
        return bool(cells.displacement_check(state.x, self.x_ref, self.skin * self.skin,
                                             self.relative))

    def rebuild_due(self, state: ParticleState) -> tuple[bool, bool]:
        """This step's schedule (once per step): (the list must be rebuilt whatever the
        displacements, the displacements are to be tested)."""
        if self._steps_since_sort >= 0:
            self._steps_since_sort += 1
        if state.layout_version != self._layout_built or getattr(self, "_forced", False):
            self._forced = False
            return True, False   # rows were added, removed or reordered: indices are stale
        self._steps_since_build += 1
        if self._steps_since_build < self.delay or self._steps_since_build % self.every:
            return False, False
        if not self.check:
            return True, False
        return False, True

    def build(self, state: ParticleState, box: Box, threads: int | None = None,
              drop_lost: bool = False, *, carried=None, owned: int | None = None) -> None:
        """Wrap, sort spatially when due, rebuild the list and carry the history over.
        ``threads``: numba's thread count now (asking numba costs ~15 µs). A contact the new
        list lacks stops the run (a pair moved beyond the list's reach within one rebuild
        interval), unless ``drop_lost``: at a run's set-up, where particles moved since the
        last list (``set``, ``displace_atoms``, a script's own moves) end their contacts.

        Across MPI ranks (``domain/``): ``state`` is the owned rows followed by ghosts,
        ``owned`` the number of owned rows (pairs of two ghosts are left out, the rows are not
        sorted here) and ``carried`` the contacts to carry as a list of parts, each as
        :meth:`contacts_by_id` gives them (this rank's first, then those that came with
        particles from other ranks; the first copy of a contact wins)."""
        n = state.n
        rows_kept = (carried is None and self._layout_built == state.layout_version
                     and self.n_pairs > 0)
        if carried is not None:
            old = carried
        else:
            old = ((self.start, self.j, self.hist) if rows_kept
                   else [self._collect_by_saved_ids()])
        periodic = box.periodic
        any_periodic = bool(periodic.any())
        if any_periodic and owned is None:   # over MPI the domain wrapped every row already
            cells.wrap_periodic(state.x, state.image, box.lo, box.length, periodic)
        box.shrink_wrap(state.x, state.radius)
        length = box.length
        extra = self.reach + self.skin
        if any_periodic:
            rmax = float(state.radius.max()) if n else 0.0
            self._check_periodic_size(box, periodic, 2.0 * rmax + extra)
        grids = make_grids(self.collections, state.radius, state.type, box.lo, length, extra,
                           self._cell_factor, self.grids)
        if owned is None and self.sort_every > 0 and (self._steps_since_sort < 0
                                    or self._steps_since_sort >= self.sort_every):
            if rows_kept:       # the rows are about to move: name the contacts by ids
                old, rows_kept = [self._collect_by_saved_ids()], False
            self._sort(state, grids)
        per_row = self._scanned_per_row
        if threads is None:
            threads = numba.get_num_threads()
        self.start, self.j, self.image, stats = cells.build_half_list(
            state.x, state.radius, grids, periodic, length, extra,
            _CHUNKS_PER_THREAD * threads if threads > 1 else 1, per_row, threads,
            self.start if rows_kept else None)
        self._scanned_per_row = self.j.shape[0] / max(1, n)
        if owned is not None:
            self.start, self.j, self.image = owned_rows.drop_ghost_pairs(
                self.start, self.j, self.image, owned, state.id)
        self.grids = grids
        self._cell_factor = adapt_cell_factors(
            self._cell_factor if self._cell_factor.shape[0] == grids.count
            else np.ones(grids.count), stats)
        self.hist = np.zeros((self.n_pairs, self.hist_len))
        if rows_kept:
            old_start, old_j, old_hist = old
            expected = carry.kept_count(old_start, old_hist)
            found = carry.restore_in_place(old_start, old_j, old_hist, self.start, self.j,
                                           self.flip, self.hist) if expected else 0
        else:
            expected, found = self._carry_parts(state, old, owned)
        if found != expected and not drop_lost:
            raise SimulationError(
                f"{expected - found} contacts lost their history at a neighbour rebuild, "
                f"{self._lost_contact(state, box, old, rows_kept)} (a pair moved beyond the "
                "list cutoff within one rebuild interval); the time step is probably too large "
                "or the skin too small")
        period = (tuple(length.tolist()), tuple(periodic.tolist()))
        if period != self._period:      # the shifts change only with the box
            self.shifts = cells.image_shifts(length, periodic)
            self._period = period
        self.x_ref = state.x.copy()
        self._layout_built = state.layout_version
        self._saved_ids = state.id.copy()
        self._steps_since_build = 0
        self.builds += 1

    def _carry_parts(self, state, parts, owned: int | None) -> tuple[int, int]:
        """History of ``parts`` into the new list: through an id -> row table where the ids
        allow one, else merged by key and found by binary search. Returns (rows that had to
        find a home, rows that found one)."""
        # over MPI (``owned`` given) a contact is this rank's when its keeper is owned
        keeper_owned = owned is not None
        owned = state.n if owned is None else owned
        parts = [p for p in parts if p[0].shape[0]]
        if not parts:       # a first build: its start-up need not load the kernels
            return 0, 0
        ids = state.id[:state.n]
        lo, table, unique = carry.row_table(ids) if carry.ids_dense(ids) else (0, None, False)
        if unique:
            filled = np.zeros(self.n_pairs, dtype=np.bool_)
            expected = found = 0
            for keys, rows, low_first in parts:
                e, f = carry.place(self.start, self.j, ids, owned, lo, table, keys, rows,
                                   low_first, self.flip, self.hist, filled, keeper_owned)
                expected, found = expected + e, found + f
            return expected, found
        keys, rows, low_first = carry.merge(parts, ids[:owned], self.hist_len,
                                            keeper_owned=keeper_owned)
        found = carry.restore(self.start, self.j, ids, keys, rows, low_first, self.flip,
                              self.hist) if keys.shape[0] else 0
        return keys.shape[0], found

    def _lost_contact(self, state: ParticleState, box: Box, old, rows_kept: bool) -> str:
        """Names the first contact the new list lost: its particles' ids and how far apart
        they are now (the error path only, in numpy)."""
        ids = state.id
        pairs_new = np.repeat(np.arange(state.n), np.diff(self.start))
        new_keys = _id_keys(ids[pairs_new], ids[self.j])
        if rows_kept:
            old_start, old_j, old_hist = old
            kept = old_hist[:, ACTIVE] != 0.0
            if old_hist.shape[1] > BOND:
                kept |= old_hist[:, BOND] != 0.0
            rows = np.repeat(np.arange(old_start.shape[0] - 1), np.diff(old_start))
            old_keys = _id_keys(ids[rows], ids[old_j])[kept]
        else:
            old_keys = np.concatenate([part[0] for part in old])
        lost = old_keys[~np.isin(old_keys, new_keys)]
        if lost.size == 0:
            return "which one could not be told"
        a, b = int(lost[0] >> 32), int(lost[0] & 0xFFFFFFFF)
        ia, ib = state.index_of(np.array([a, b]))
        d = state.x[ia] - state.x[ib]
        periodic = box.periodic
        d[periodic] -= box.length[periodic] * np.round(d[periodic] / box.length[periodic])
        gap = float(np.linalg.norm(d)) - float(state.radius[ia] + state.radius[ib])
        return (f"first the one of particles {a} and {b} (now {gap:.3g} apart at the surfaces, "
                f"list reach {self.reach + self.skin:.3g})")

    def _sort(self, state: ParticleState, grids: Grids) -> None:
        """Order the particles by cell of the finest grid, so neighbours sit close in memory."""
        order = cells.finest_cell_order(state.x, grids)
        state.permute(order)
        grids.coll = grids.coll[order]
        self._steps_since_sort = 0

    def built_ids(self) -> np.ndarray:
        """The ids of the rows the list was built over, in row order."""
        return self._saved_ids

    def contacts_by_id(self, sort: bool = True):
        """The active contacts and intact bonds as (pair keys, history rows, whether the lower
        id owns the row), sorted by key unless not ``sort``: what a rebuild carries, and what
        ranks exchange."""
        return self._collect_by_saved_ids(sort)

    def _collect_by_saved_ids(self, sort: bool = False):
        """Active contacts of the current list, named by the ids saved at its build (rows may
        have been appended or removed since, ids stay)."""
        if self._layout_built < 0 or self.n_pairs == 0:
            return (np.zeros(0, dtype=np.int64), np.zeros((0, self.hist_len)),
                    np.zeros(0, dtype=np.bool_))
        if sort:
            return carry.collect(self.start, self.j, self._saved_ids, self.hist)
        return carry.collect_unsorted(self.start, self.j, self._saved_ids, self.hist)

    @staticmethod
    def _check_periodic_size(box: Box, periodic: np.ndarray, cutoff: float) -> None:
        for ax in np.flatnonzero(periodic):
            if box.length[ax] < 2.0 * cutoff:
                raise InputError(
                    f"periodic box length {box.length[ax]:g} along {'xyz'[ax]} is shorter than twice "
                    f"the neighbour cutoff {cutoff:g} (largest diameter + skin + JKR reach); "
                    "enlarge the box or reduce the skin")


def _id_keys(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The pair key of ``carry._key`` (lower id in the high word) for arrays of ids."""
    lo, hi = np.minimum(a, b).astype(np.int64), np.maximum(a, b).astype(np.int64)
    return (lo << 32) | hi
