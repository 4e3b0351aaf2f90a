"""Particle–particle contacts: the chosen model, its coefficient table and composed kernel,
run over the neighbour list with per-chunk force buffers (race-free in parallel)."""
from __future__ import annotations

import numba
import numpy as np

from ..integrate.kernels import reduce_buffers
from .compose import compose_model
from .model import ContactModel, parse_model
from .table import build_table, max_reach


class PairInteraction:
    def __init__(self, model: ContactModel | str):
        self.model = parse_model(model) if isinstance(model, str) else model
        self.coef = None
        self.kernels = None
        self._fbuf = np.zeros((1, 0, 3))
        self._tbuf = np.zeros((1, 0, 3))

    def setup(self, sim) -> None:
        self.coef = build_table(self.model, sim.materials, sim.ntypes)
        self.kernels = compose_model(self.model)

    def reach(self, r_max: float) -> float:
        return max_reach(self.model, self.coef, r_max)

    def contact_table(self, sim) -> dict:
        """Every contact now (for output): particle ids and positions of both partners (the
        second one in the image next to the first), normal and tangential force on the first,
        overlap δ, contact radius a, and whether it is held in the JKR neck (δ < 0)."""
        s = sim.state
        nl = sim.neighbor
        i, j, k, fn, ft, delta, a = self.kernels.pair_contacts(
            s.x, s.v, s.omega, s.radius, s.mass, s.type, nl.start, nl.j, nl.image, nl.shifts,
            nl.hist, self.coef, sim.dt)
        return {"id1": s.id[i], "id2": s.id[j], "x1": s.x[i],
                "x2": s.x[j] - nl.shifts[nl.image[k]], "fn": fn, "ft": ft, "delta": delta,
                "contact_radius": a, "neck": delta < 0.0}

    def compute(self, sim, update: bool) -> None:
        """Overwrite f and torque with the contact forces and torques."""
        s = sim.state
        nl = sim.neighbor
        chunks = max(1, min(numba.get_num_threads(), s.n // 64 + 1))
        if chunks == 1:
            # one chunk: the kernel accumulates straight into f and torque, nothing to reduce
            self.kernels.pair_forces(s.x, s.v, s.omega, s.radius, s.mass, s.type, nl.start, nl.j,
                                     nl.image, nl.shifts, nl.hist, self.coef, sim.dt, update,
                                     s.f[None], s.torque[None])
            return
        if self._fbuf.shape[:2] != (chunks, s.n):
            self._fbuf = np.zeros((chunks, s.n, 3))
            self._tbuf = np.zeros((chunks, s.n, 3))
        self.kernels.pair_forces(s.x, s.v, s.omega, s.radius, s.mass, s.type, nl.start, nl.j,
                                 nl.image, nl.shifts, nl.hist, self.coef, sim.dt, update,
                                 self._fbuf, self._tbuf)
        reduce_buffers(self._fbuf, self._tbuf, s.f, s.torque)
