"""Spatial decomposition over MPI ranks, as LAMMPS does it, on mpi4py.

Between runs every rank holds every particle (the script's commands, ``set``, groups,
variables, restarts and data files then mean what they mean on one rank, and a restart written
by any number of ranks is the one-rank file). A run hands each rank the particles of its brick
(:meth:`Domain.start_run`) and gathers them back at its end (:meth:`Domain.end_run`). In the
run, at every neighbour-list build (:meth:`Domain.rebuild`):

1. owned particles that left the brick move to their new rank with every per-atom field and
   the history of their contacts (tangential springs, JKR neck flags, bonds, rolling state);
2. each rank sends the particles within the ghost cutoff of another rank's brick (largest
   diameter + JKR reach + bond and cohesion reach + skin) to it as ghosts;
3. the list is built over owned + ghost rows, carrying the history by particle ids.

Between builds ghost positions, velocities and spins travel to the ghosts
(:meth:`Domain.forward`) and, after the contact forces, the ghosts' forces and torques back to
their owners (:meth:`Domain.reverse`). A pair of an owned and a ghost particle is computed on
one rank only, the one that owns its keeper (one of its two particles, picked by a hash of
their ids: ``neighbor/owned.py``; LAMMPS' ``newton on``), which alone keeps its history; so a
pair across a boundary feels the force it would on one rank (up to the order of summation).
"""
from __future__ import annotations

import time
from contextlib import contextmanager

import numpy as np

from ..core.state import ParticleState
from ..neighbor import cells
from .balance import FixBalance, rebalance
from . import kernels
from .ghosts import GHOST_FIELDS, GhostedView, key_ids, merge_contacts, parts_empty
from .grid import Grid, choose_shape

_TAG_FORWARD = 71
_TAG_REVERSE = 72
_WIDTH = 9          # x, v, omega of one ghost


class Domain:
    """The decomposition of one simulation over the ranks of ``comm``."""

    def __init__(self, comm, processors=(None, None, None)):
        from mpi4py import MPI
        self._mpi = MPI
        self.comm = comm
        self.rank = comm.Get_rank()
        self.size = comm.Get_size()
        self.processors = tuple(processors)
        self.grid: Grid | None = None
        self.view: GhostedView | None = None
        self.cutoff = 0.0
        self._send: list[tuple[int, np.ndarray]] = []
        self._recv: list[tuple[int, int, int]] = []
        self._pending = None          # contacts to carry at the next build, from a gather
        self._state_layout = -1
        self._view_layout = 0
        self._sorted_at = -(1 << 62)
        self._deleted: list[np.ndarray] = []
        self._frozen: dict[str, np.ndarray] = {}   # fix vectors reduced at the last run's end
        self._contacts: dict | None = None          # contact totals of the last global view
        self._value, self._value_out = np.zeros(1), np.zeros(1)
        self._moved, self._moved_out = np.zeros(8), np.zeros(8)
        self.relative = False         # the list's relative displacement test (set per run)
        self.ghost_count = 0
        self.migrated = 0
        self.builds = 0
        self.forward_values = 0       # doubles received by forward communication in this run
        self._reverse_pending = None  # ghost forces posted by reverse(), not yet added
        # the owned rows other ranks hold as ghosts, the only ones that get ghost forces, are
        # rows border_start .. n - 1 (_border_rows_last puts them there)
        self.border_start = 0
        self.waited = 0.0             # seconds in MPI calls that wait for other ranks
        # the state holds this rank's particles only (in a run, outside the global views):
        # group functions and compute reduce then reduce over the ranks (domain/reduce.py)
        self.partial = False

    @property
    def root(self) -> bool:
        return self.rank == 0

    # -- reductions --------------------------------------------------------------------------
    def max(self, value: float) -> float:
        return self._timed(self.comm.allreduce, value, op=self._mpi.MAX)

    def min(self, value: float) -> float:
        return self._timed(self.comm.allreduce, value, op=self._mpi.MIN)

    def sum(self, value):
        return self._timed(self.comm.allreduce, value, op=self._mpi.SUM)

    def _max_buffered(self, value: float) -> float:
        self._value[0] = value
        self._timed(self.comm.Allreduce, self._value, self._value_out, op=self._mpi.MAX)
        return float(self._value_out[0])

    def _timed(self, call, *args, **kwargs):
        """``call`` with its time counted as waiting (``fix balance ... weight time``)."""
        start = time.perf_counter()
        out = call(*args, **kwargs)
        self.waited += time.perf_counter() - start
        return out

    # -- a run's start and end ---------------------------------------------------------------
    def start_run(self, sim) -> None:
        """Every rank holds every particle: keep the owned ones; the contacts go along to the
        first build."""
        box = sim.box
        shape = choose_shape(self.size, box.length, self.processors)
        given = sim.processor_cuts           # ``balance``, for the grid shape it was made on
        cuts = [given[a] if a in given and len(given[a]) == p + 1
                else np.linspace(0.0, 1.0, p + 1) for a, p in enumerate(shape)]
        self.grid = Grid(shape, box.lo, box.hi, box.periodic, cuts)
        self._contacts = None
        for fix_id in self._frozen:          # each rank's own sums again (global_view adds)
            if fix_id in sim.fixes:
                vars(sim.fixes[fix_id]).pop("compute_vector", None)
        self._frozen = {}
        nl = sim.neighbor
        self._pending = nl.contacts_by_id()
        s = sim.state
        if box.periodic.any():
            cells.wrap_periodic(s.x, s.image, box.lo, box.length, box.periodic)
        s.remove(np.flatnonzero(self.grid.owner(s.x) != self.rank))
        self.partial = True
        self.view = None
        self.forward_values = 0
        self.migrated = 0
        self.builds = 0

    def end_run(self, sim) -> None:
        """Every rank gets every particle back (in id order) and a list over them all, built
        with every contact's history: the state between runs is the one-rank state."""
        s = sim.state
        nl = sim.neighbor
        contacts = self._own_contacts(sim)
        self._pending = None
        everything = self.comm.allgather((_copy_rows(s), contacts))
        _replace_rows(s, [e[0] for e in everything])
        self.partial = False
        width = nl.hist_len
        merged = merge_contacts([e[1] for e in everything], s.id, width)
        nl.build(s, sim.box, sim.threads_now, drop_lost=True, carried=[merged])
        self.view = None
        self._state_layout = -1
        # the next run starts from this run's cuts (moved by fix balance, as LAMMPS keeps them)
        sim.processor_cuts = dict(enumerate(c.copy() for c in self.grid.cuts))
        # between runs a fix's global vector (f_ID in print, variables) is the ranks' total
        for fix in sim.fixes.values():
            for arr in fix.summed_arrays():
                if arr.dtype == np.float64 and arr.size:
                    self.comm.Allreduce(arr.copy(), arr, op=self._mpi.SUM)
        self._frozen = self._reduce_fix_vectors(sim)
        for fix_id, values in self._frozen.items():
            sim.fixes[fix_id].compute_vector = lambda _sim, v=values: v.copy()

    @contextmanager
    def replicated(self, sim):
        """Every particle on every rank for the length of the block (insertion: the same seed
        places the same particles whatever the rank count); then each keeps its own again."""
        s = sim.state
        contacts = self._own_contacts(sim)
        everything = self.comm.allgather((_copy_rows(s), contacts))
        _replace_rows(s, [e[0] for e in everything])
        self.partial = False
        try:
            yield
        finally:
            self.partial = True
            self._pending = merge_contacts([e[1] for e in everything], s.id,
                                           sim.neighbor.hist_len)
            s.remove(np.flatnonzero(self.grid.owner(s.x) != self.rank))

    @contextmanager
    def global_view(self, sim):
        """Every rank sees every particle, in id order, for the block, and the global vectors
        of fixes that sum over their particles (``Fix.reduction``: mesh forces, mass flow) are
        reduced over the ranks: thermo, dumps and the fixes that read global values (ave/time,
        print) then see what one process would. Nothing written to the particles in the block
        is kept."""
        summed = [(arr, arr.copy()) for fix in sim.fixes.values()
                  for arr in fix.summed_arrays() if arr.dtype == np.float64 and arr.size]
        for arr, own in summed:
            self.comm.Allreduce(own, arr, op=self._mpi.SUM)
        reduced = self._reduce_fix_vectors(sim)
        self._contacts = self._count_contacts(sim)
        parts = self.comm.allgather(_copy_rows(sim.state))
        full = ParticleState(capacity=1)
        for name in sim.state.field_names():
            if not full.has_field(name):
                full.add_field(name, *sim.state.field_spec(name))
        _replace_rows(full, parts)
        full.next_id = sim.state.next_id
        full.layout_version = -1            # no list describes these rows
        saved, partial = sim.state, self.partial
        sim.state = full
        self.partial = False
        for fix_id, values in reduced.items():
            sim.fixes[fix_id].compute_vector = lambda _sim, v=values: v.copy()
        try:
            yield
        finally:
            sim.state, self.partial = saved, partial
            for arr, own in summed:
                arr[...] = own
            for fix_id in reduced:
                vars(sim.fixes[fix_id]).pop("compute_vector", None)

    def contact_totals(self, sim) -> dict:
        """The contact statistics the last ``global_view`` counted (every rank took part)."""
        return self._contacts if self._contacts is not None else self._count_contacts(sim)

    def _count_contacts(self, sim) -> dict:
        from ..contact.diagnostics import owned_contact_counts
        nl, v = sim.neighbor, self.view
        if v is None or sim.pair is None:
            ends = neck2 = 0
        else:
            ends, neck2 = owned_contact_counts(v.x, v.radius, nl.start, nl.j, nl.image,
                                               nl.shifts, nl.hist, v.nlocal)
        local = np.array([ends, neck2, 0 if v is None else v.nlocal], dtype=np.int64)
        total = np.empty_like(local)
        self.comm.Allreduce(local, total, op=self._mpi.SUM)
        contacts, neck, n = int(total[0]) // 2, int(total[1]) // 2, int(total[2])
        return {"contacts": contacts, "coordination": 2.0 * contacts / n if n else 0.0,
                "neck_contacts": neck, "per_particle": None}

    def _reduce_fix_vectors(self, sim) -> dict[str, np.ndarray]:
        from ..core.errors import JkrdemError
        ops = {"sum": self._mpi.SUM, "max": self._mpi.MAX}
        out = {}
        for fix_id, fix in sim.fixes.items():
            op = getattr(fix, "reduction", None)
            if op is None or not hasattr(fix, "compute_vector") or fix.summed_arrays():
                continue        # a vector made from summed arrays is right once they are
            try:
                local = np.ascontiguousarray(fix.compute_vector(sim), dtype=np.float64)
            except JkrdemError:         # a fix without the vector (mesh/surface, no stress)
                continue
            total = np.empty_like(local)
            self.comm.Allreduce(local, total, op=ops[op])
            out[fix_id] = total
        return out

    def _own_contacts(self, sim):
        if self._pending is not None:
            return self._pending
        if self.view is None:
            return parts_empty(sim.neighbor.hist_len)
        return sim.neighbor.contacts_by_id(sort=False)

    # -- a step -----------------------------------------------------------------------------
    def forget(self, ids: np.ndarray) -> None:
        """Particles deleted in the run (an outlet): at the next build every rank drops their
        contacts (a ghost copy elsewhere held them too)."""
        self._deleted.append(np.asarray(ids, dtype=np.int64).copy())

    def rows_as_built(self, s) -> bool:
        """Whether the owned rows are those the list was built over (no insertion, deletion
        or migration since): then its first rows' reference places are theirs."""
        return self.view is not None and s.layout_version == self._state_layout

    def needs_rebuild(self, sim) -> bool:
        """Some rank's rows changed, or some pair may have closed in by more than the skin:
        all rebuild. One reduction of the ranks' |u|max and boxes of displacements u, so the
        test is the one rank's (``cells.must_rebuild``): a pour's falling cloud, on a rank of
        its own, is not rebuilt more often than on one process."""
        s, nl = sim.state, sim.neighbor
        test = False
        if self.view is None or s.layout_version != self._state_layout:
            must = True
        else:
            must, test = nl.rebuild_due(self.view)
        # [must, |u|²max, -min u, max u]: one MAX reduction gives the global box
        buf = self._moved
        buf[0] = 1.0 if must else 0.0
        buf[1:] = -np.inf
        if test and not must:
            stats = sim.moved_stats
            if stats is None:
                stats = cells.displacement_stats(s.x, nl.x_ref[:s.n])
            buf[1] = stats[0]
            buf[2:5] = -stats[1:4]
            buf[5:8] = stats[4:7]
        out = self._moved_out
        self._timed(self.comm.Allreduce, buf, out, op=self._mpi.MAX)
        if out[0] > 0.0:
            return True
        if not test:
            return False
        stats = np.concatenate((out[1:2], -out[2:5], out[5:8]))
        return bool(cells.must_rebuild_from(stats, nl.skin * nl.skin, self.relative))

    def rebuild(self, sim, drop_lost: bool = False) -> None:
        s, box, nl = sim.state, sim.box, sim.neighbor
        contacts = self._own_contacts(sim)
        self._pending = None
        if box.periodic.any():
            cells.wrap_periodic(s.x, s.image, box.lo, box.length, box.periodic)
        for fix in sim.fixes.values():
            if isinstance(fix, FixBalance) and fix.due(sim.step):
                rebalance(self, sim, fix)
        received, deleted = self._migrate(s, contacts)
        self._sort_when_due(s, nl, sim.step)
        parts = [contacts] + received
        if deleted.size:
            parts = [_without(part, deleted) for part in parts]
        # the same reach and ghost cutoff on every rank (the rows changed on some ranks only)
        r_max = self._max_buffered(float(s.radius.max()) if s.n else 0.0)
        nl.reach = sim.pair.reach(r_max) if sim.pair is not None else 0.0
        self.cutoff = 2.0 * r_max + nl.reach + nl.skin
        ghosts = self._borders(s)
        self._view_layout += 1
        view = GhostedView(s, ghosts["id"].shape[0], self._view_layout)
        view.fill_ghosts(ghosts)
        self.view = view
        self.ghost_count = view.n - view.nlocal
        nl.build(view, box, sim.threads_now, drop_lost=drop_lost, carried=parts,
                 owned=view.nlocal)
        self._state_layout = sim._layout_seen = s.layout_version
        self.builds += 1

    def _migrate(self, s, contacts) -> tuple[list, np.ndarray]:
        """Owned particles outside the brick go to their owner, with their contacts; the ids
        deleted here since the last build go to every rank. Returns the contacts received and
        every rank's deleted ids."""
        dest = self.grid.owner(s.x)
        leaving = dest != self.rank
        deleted = (np.concatenate(self._deleted) if self._deleted
                   else np.zeros(0, dtype=np.int64))
        self._deleted = []
        sends = [(None, None, deleted)] * self.size
        if leaving.any():
            a, b = key_ids(contacts[0])
            for r in np.unique(dest[leaving]):
                rows = np.flatnonzero(dest == r)
                ids = s.id[rows]
                sel = np.isin(a, ids) | np.isin(b, ids)
                sends[int(r)] = (_copy_rows(s, rows), tuple(c[sel] for c in contacts), deleted)
        received = self._timed(self.comm.alltoall, sends)
        if leaving.any():
            s.remove(np.flatnonzero(leaving), keep_order=False)
        parts = []
        for rows, their_contacts, _ in received:
            if rows is not None:
                s.append_rows(rows)
                parts.append(their_contacts)
                self.migrated += int(rows["id"].shape[0])
        return parts, np.concatenate([item[2] for item in received])

    def _sort_when_due(self, s, nl, step: int) -> None:
        """Owned rows in cell order every ``sort_every`` steps (LAMMPS ``atom_modify sort``):
        migrants are appended at the end, far in memory from their neighbours."""
        if nl.sort_every <= 0 or step - self._sorted_at < nl.sort_every or s.n < 2:
            return
        self._sorted_at = step
        if nl.grids is not None:
            # the cells of the last list's finest grid, as one process sorts (a coarser order
            # cost a 2 x 50k bed ~2% in the contact kernel)
            order = cells.finest_cell_order(s.x, nl.grids)
        else:
            lo, hi = s.x.min(axis=0), s.x.max(axis=0)
            edge = max(float((hi - lo).max()) / 64.0, 1e-300)
            cell = np.floor((s.x - lo) / edge).astype(np.int64)
            order = np.lexsort((cell[:, 0], cell[:, 1], cell[:, 2]))
        s.permute(order)

    def _borders(self, s) -> dict[str, np.ndarray]:
        """Send each rank the owned particles it needs as ghosts; returns the ghosts received."""
        targets = self._border_rows_last(s, self.grid.ghost_targets(s.x, self.rank,
                                                                    self.cutoff))
        sends = [None] * self.size
        self._send = []
        for r, rows in enumerate(targets):
            if rows.size:
                sends[r] = {name: getattr(s, name)[rows] for name in GHOST_FIELDS}
                self._send.append((r, rows))
        received = self._timed(self.comm.alltoall, sends)
        self._recv = []
        offset = 0
        chunks = []
        for r, item in enumerate(received):
            if item is not None and item["id"].shape[0]:
                count = int(item["id"].shape[0])
                self._recv.append((r, offset, count))
                offset += count
                chunks.append(item)
        if not chunks:
            return {name: getattr(s, name)[:0] for name in GHOST_FIELDS}
        return {name: np.concatenate([c[name] for c in chunks]) for name in GHOST_FIELDS}

    def _border_rows_last(self, s, targets: list[np.ndarray]) -> list[np.ndarray]:
        """The rows other ranks need as ghosts (``targets``, per rank) become the last owned
        rows, from :attr:`border_start` on: the drift of the others need not wait for the ghost forces
        (:meth:`reverse`). Each border row before them trades places with a non-border row
        among them, so a few rows move and the cell order of the rest stays."""
        n = s.n
        border = np.zeros(n, dtype=bool)
        for rows in targets:
            border[rows] = True
        first = self.border_start = n - int(np.count_nonzero(border))
        early = np.flatnonzero(border[:first])
        if early.size == 0:
            return targets
        late = first + np.flatnonzero(~border[first:])
        s.swap(early, late)
        moved = np.arange(n)
        moved[early], moved[late] = late, early
        return [moved[rows] for rows in targets]

    def forward(self) -> None:
        """Ghost positions, velocities and spins from their owners (every step between builds)."""
        view = self.view
        MPI = self._mpi
        requests, keep = [], []
        for r, offset, count in self._recv:
            buf = np.empty((count, _WIDTH))
            keep.append((buf, offset, count))
            requests.append(self.comm.Irecv(buf, source=r, tag=_TAG_FORWARD))
        for r, rows in self._send:
            buf = kernels.pack_motion(view.x, view.v, view.omega, rows)
            keep.append((buf, 0, 0))
            requests.append(self.comm.Isend(buf, dest=r, tag=_TAG_FORWARD))
        self._timed(MPI.Request.Waitall, requests)
        base = view.nlocal
        for buf, offset, count in keep:
            if count:
                kernels.unpack_motion(view.x, view.v, view.omega, base + offset, buf)
                self.forward_values += buf.size

    def reverse(self) -> None:
        """The contact forces and torques on ghosts to their owners, added to theirs (each
        pair is computed on one rank: ``neighbor/owned.py``), after every force computation.
        The sends mirror :meth:`forward`'s; each rank adds what it receives in rank order.

        It only posts the messages: the step goes on with work that needs no ghost force
        (fixes that only add forces, the drift of the rows no other rank holds as ghosts:
        :attr:`border_start`) and :meth:`finish_reverse` adds them when they are due. A rank
        then waits for the slowest rank's contact forces only where it needs them, instead of
        at the end of its own."""
        view = self.view
        requests, incoming = [], []
        for r, rows in self._send:
            buf = np.empty((rows.shape[0], 6))
            incoming.append((rows, buf))
            requests.append(self.comm.Irecv(buf, source=r, tag=_TAG_REVERSE))
        outgoing = []       # the send buffers live until Waitall
        for r, offset, count in self._recv:
            buf = kernels.pack_forces(view.f, view.torque, view.nlocal + offset, count)
            outgoing.append(buf)
            requests.append(self.comm.Isend(buf, dest=r, tag=_TAG_REVERSE))
        self._reverse_pending = (requests, incoming, outgoing)

    @property
    def reverse_pending(self) -> bool:
        return self._reverse_pending is not None

    def finish_reverse(self) -> None:
        """Wait for the ghost forces :meth:`reverse` posted and add them (nothing if none
        are pending)."""
        pending = self._reverse_pending
        if pending is None:
            return
        self._reverse_pending = None
        requests, incoming, _ = pending
        self._timed(self._mpi.Request.Waitall, requests)
        view = self.view
        for rows, buf in incoming:
            kernels.add_forces(view.f, view.torque, rows, buf)

    def describe(self, threads: int) -> str:
        shape = self.grid.describe() if self.grid is not None else "?"
        return f"{self.size} MPI ranks ({shape} grid) x {threads} thread(s)"


def _without(part, ids: np.ndarray):
    """A part's contacts less those of the particles ``ids``."""
    if part[0].shape[0] == 0:
        return part
    a, b = key_ids(part[0])
    keep = ~(np.isin(a, ids) | np.isin(b, ids))
    return tuple(c[keep] for c in part)


def _copy_rows(s: ParticleState, rows=None) -> dict[str, np.ndarray]:
    data = s.rows_of(slice(None) if rows is None else rows)
    return {name: np.array(arr, copy=True) for name, arr in data.items()}


def _replace_rows(s: ParticleState, parts: list[dict[str, np.ndarray]]) -> None:
    """``s`` becomes the particles of ``parts`` in id order."""
    parts = [p for p in parts if p["id"].shape[0]]
    s.remove(np.arange(s.n))
    if not parts:
        return
    data = {name: np.concatenate([p[name] for p in parts]) for name in parts[0]}
    order = np.argsort(data["id"], kind="stable")
    s.append_rows({name: arr[order] for name, arr in data.items()})
