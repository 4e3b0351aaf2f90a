"""``fix ID group balance Nfreq thresh shift dims Niter stopthresh`` (LAMMPS ``fix balance``):
during a run, every Nfreq steps at the next neighbour-list build, when the largest rank holds
more than ``thresh`` times the mean number of particles, the cuts along ``dims`` move to the
particle-count quantiles. Each rank bins its particles along the axis (4096 bins), the bins are
summed over the ranks, and every rank reads the same cuts off the summed histogram; the build
that follows moves the particles to their new ranks. On one process it does nothing (it says
so once). ``balance_now`` is the ``balance`` command between runs."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from ..integrate.fixes import Fix

BINS = 4096


class FixBalance(Fix):
    def __init__(self, id: str, every: int, thresh: float, dims: str, group: str = "all"):
        super().__init__(id, group)
        if every < 0:
            raise InputError(f"fix balance: Nfreq must be >= 0, got {every}", token=str(every))
        if thresh < 1.0:
            raise InputError(f"fix balance: thresh must be >= 1.0, got {thresh}",
                             token=str(thresh))
        self.every, self.thresh, self.dims = int(every), float(thresh), dims
        self.last = None            # step of the last balance
        self.imbalance = 1.0        # f_ID: largest count / mean after the last balance
        self.balances = 0

    def setup(self, sim) -> None:
        if sim.comm is None:
            sim.log(f"note: fix {self.id} balance has no effect on one process")

    def due(self, step: int) -> bool:
        return self.last is None or (self.every > 0 and step - self.last >= self.every)

    def compute_scalar(self, sim) -> float:
        return self.imbalance


def rebalance(domain, sim, fix: FixBalance) -> None:
    """New cuts for ``domain.grid`` when the counts are out of balance (every rank calls it)."""
    s = sim.state
    fix.last = sim.step
    n = s.n
    largest, total = domain.max(float(n)), domain.sum(float(n))
    mean = total / domain.size
    imbalance = largest / mean if mean > 0 else 1.0
    fix.imbalance = imbalance
    if imbalance <= fix.thresh or total == 0:
        return
    grid = domain.grid
    box = sim.box
    for ax in ("xyz".index(c) for c in fix.dims):
        parts = grid.shape[ax]
        if parts == 1:
            continue
        frac = (s.x[:, ax] - grid.lo[ax]) / (grid.hi[ax] - grid.lo[ax])
        if box.periodic[ax]:
            frac = frac - np.floor(frac)
        counts = np.histogram(np.clip(frac, 0.0, 1.0), bins=BINS, range=(0.0, 1.0))[0]
        counts = counts.astype(np.int64)
        summed = np.empty_like(counts)
        domain.comm.Allreduce(counts, summed, op=domain._mpi.SUM)
        cdf = np.concatenate([[0], np.cumsum(summed)]).astype(np.float64)
        edges = np.linspace(0.0, 1.0, BINS + 1)
        targets = cdf[-1] * np.arange(1, parts) / parts
        inner = np.interp(targets, cdf, edges)
        grid.cuts[ax] = np.concatenate([[0.0], inner, [1.0]])
    fix.balances += 1


def balance_now(sim, axes: str, thresh: float, uniform: bool) -> None:
    """The ``balance`` command: between runs every rank holds every particle, so each computes
    the same cuts, at the exact count quantiles, into ``sim.processor_cuts``."""
    if sim.comm is None:
        sim.warn("balance has no effect on one process")
        return
    from .grid import Grid, choose_shape
    box = sim.box
    if box is None:
        raise InputError("balance needs the box", command="balance")
    shape = choose_shape(sim.comm.Get_size(), box.length, sim.processors)
    cuts = dict(sim.processor_cuts)
    x = sim.state.x

    def grid() -> Grid:
        return Grid(shape, box.lo, box.hi, box.periodic,
                    [cuts[a] if a in cuts and len(cuts[a]) == p + 1 else np.linspace(0, 1, p + 1)
                     for a, p in enumerate(shape)])

    before = _imbalance(grid(), x)
    if not uniform and before <= thresh:
        sim.log(f"balance: imbalance {before:.3f} within {thresh:g}; cuts kept")
        return
    for ax in ("xyz".index(c) for c in axes):
        if uniform or sim.state.n == 0:
            cuts.pop(ax, None)
            continue
        frac = (x[:, ax] - box.lo[ax]) / box.length[ax]
        if box.periodic[ax]:
            frac = frac - np.floor(frac)
        inner = np.quantile(frac, np.arange(1, shape[ax]) / shape[ax])
        cuts[ax] = np.concatenate([[0.0], inner, [1.0]])
    sim.processor_cuts = cuts
    after = grid()
    sim.log(f"balance: imbalance {before:.3f} -> {_imbalance(after, x):.3f} (largest subdomain "
            f"count / mean) on the {after.describe()} grid")


def _imbalance(grid, x: np.ndarray) -> float:
    if x.shape[0] == 0:
        return 1.0
    counts = np.bincount(grid.owner(x), minlength=grid.size)
    return float(counts.max() / counts.mean())
