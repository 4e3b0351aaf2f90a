"""Particle–particle contacts: the chosen model, its coefficient table and composed kernel,
run over the neighbour list with per-chunk force buffers (race-free in parallel)."""
from __future__ import annotations

import numpy as np

from . import precompile
from .compose import compose_model
from .drivers import ChunkAddress, pair_chunk_args, pair_forces
from .history import BOND, row_length
from .model import ContactModel, parse_model
from .table import build_table, coarse_graining_issues, max_reach


class PairInteraction:
    def __init__(self, model: ContactModel | str):
        self.model = parse_model(model) if isinstance(model, str) else model
        self.coef = None
        self.kernels = None
        self._chunking = None          # (list arrays, chunks) the side buffers were sized for
        self._address = ChunkAddress()
        self.chunks = 1
        self._r_min: float | None = None
        self._ts_create: int | None = None      # tsCreateBond (cohesion bond)

    def setup(self, sim) -> None:
        self.coef = build_table(self.model, sim.materials, sim.ntypes)
        self.kernels = compose_model(self.model)
        # the list's rows get exactly the history columns this model's kernel uses
        sim.neighbor.fit_history(row_length(self.model))
        s = sim.state
        self._r_min = float(s.radius.min()) if s.n else None
        self._warn_coarse_graining(sim)
        if self.model.cohesion == "bond" and not self.model.create_bond_always:
            self._ts_create = round(sim.materials.scalar("tsCreateBond"))
            nl = sim.neighbor
            if self._ts_create <= sim.step and not np.any(nl.hist[:, BOND] != 0.0):
                sim.warn(f"cohesion bond: tsCreateBond {self._ts_create} is not after the "
                         f"current step {sim.step}, so no bond will be created (bonds form in "
                         "the step numbered tsCreateBond; or use createBondAlways on)")

    def _warn_coarse_graining(self, sim) -> None:
        """``coarsegraining ... model_check warn``: one warning per model part without a known
        scaling, for the pair model and every wall model (``error`` refuses them in the
        coefficient table, ``off`` says nothing)."""
        cg = sim.materials.coarse_graining
        if not cg.active or cg.model_check != "warn":
            return
        models = [self.model] + [f.model for f in sim.fixes.values()
                                 if isinstance(getattr(f, "model", None), ContactModel)]
        for model in models:
            for issue in coarse_graining_issues(model):
                sim.warn(f"coarsegraining {cg.factor:g}: {issue} has no known "
                         "coarse-graining scaling; it runs unscaled (model_check warn)")

    def reach(self, r_max: float) -> float:
        return max_reach(self.model, self.coef, r_max, self._r_min)

    def bonds_may_form(self, sim) -> bool:
        """Whether bonds are created in the step now being computed: every step with
        ``createBondAlways on``, else the step numbered ``tsCreateBond`` (LAMMPS counts the step
        being computed as step + 1, and so does the ``run`` that ends on it)."""
        if self.model.cohesion != "bond":
            return False
        return self.model.create_bond_always or sim.step + 1 == self._ts_create

    def contact_table(self, sim) -> dict:
        """Every contact now (for output): particle ids and positions of both partners (the
        second one in the image next to the first), normal and tangential force on the first,
        overlap δ, contact radius a, whether it is held in the JKR neck (in contact with δ < 0)
        and whether the pair holds an intact bond (a bonded pair may be apart)."""
        s = sim.state
        nl = sim.neighbor
        precompile.wait_for(self.kernels, "pair_contacts")
        i, j, k, fn, ft, delta, a, touching, bond = self.kernels.pair_contacts(
            s.x, s.v, s.omega, s.radius, s.mass, s.type, nl.start, nl.j, nl.image, nl.shifts,
            nl.hist, self.coef, sim.dt)
        return {"id1": s.id[i], "id2": s.id[j], "x1": s.x[i],
                "x2": s.x[j] - nl.shifts[nl.image[k]], "fn": fn, "ft": ft, "delta": delta,
                "contact_radius": a, "neck": (delta < 0.0) & touching, "bond": bond != 0.0}

    def precompile_requests(self, sim) -> list:
        """The output table's kernel call (``contact_table``), for ``precompile``: asked for
        when a compute will read the table, it compiles beside the pair kernel."""
        s = sim.state
        nl = sim.neighbor
        return [(self.kernels, "pair_contacts", (s.x, s.v, s.omega, s.radius, s.mass, s.type,
                                                 nl.start, nl.j, nl.image, nl.shifts, nl.hist,
                                                 self.coef, sim.dt))]

    def compute(self, sim, update: bool, state=None) -> None:
        """Overwrite f and torque with the contact forces and torques; ``state``: the rows
        the list was built over, when not ``sim.state`` (owned and ghost rows over MPI)."""
        s = sim.state if state is None else state
        nl = sim.neighbor
        create = update and self.bonds_may_form(sim)
        chunks = max(1, min(sim.threads_now, s.n // 64 + 1))
        args = (s.x, s.v, s.omega, s.radius, s.mass, s.type, nl.start, nl.j, nl.image,
                nl.shifts, nl.hist, self.coef, sim.dt, update, create)
        if (self._chunking is None or self._chunking[0] is not nl.start
                or self._chunking[1] != chunks or self._chunking[2] is not self.kernels):
            # a list build makes a new start array; the chunk's address goes with the
            # argument arrays it was compiled for
            self._size_chunks(s.n, nl, chunks)
            self._chunk = self._address.get(self.kernels._pair_chunk, pair_chunk_args(
                *args, self._bounds, self._side_j, self._side_ft, s.f, s.torque))
            self._chunking = (nl.start, chunks, self.kernels)
        pair_forces(self._chunk, *args, self._bounds, self._side_j, self._side_ft, s.f,
                    s.torque)

    def _size_chunks(self, n: int, nl, chunks: int) -> None:
        """Row chunks (one per thread) and side buffers for partners in other chunks, sized
        exactly for this list (at every list build or thread-count change)."""
        self.chunks = chunks
        # equal shares of list entries, not of rows: the rows are sorted in space, and the
        # contacts of a heap or a bed under a falling cloud are one stretch of them
        targets = (np.arange(1, chunks, dtype=np.int64) * nl.n_pairs) // chunks
        inner = np.searchsorted(nl.start, targets, side="left")
        self._bounds = np.concatenate([[0], np.minimum(inner, n), [n]]).astype(np.int64)
        cap = 0 if chunks == 1 else int(self.kernels.side_capacity(nl.start, nl.j,
                                                                   self._bounds).max())
        self._side_j = np.zeros((chunks, cap), dtype=np.int64)
        self._side_ft = np.zeros((chunks, cap, 6))
