"""``fix ID group balance Nfreq thresh shift dims Niter stopthresh [weight style factor]``
(LAMMPS ``fix balance``): during a run, every Nfreq steps at the next neighbour-list build,
when the largest rank's load exceeds ``thresh`` times the mean, the cuts along ``dims`` move to
the load's quantiles. Each rank bins its particles' weights along the axis (4096 bins), the bins
are summed over the ranks, and every rank reads the same cuts off the summed histogram; the
build that follows moves the particles to their new ranks. On one process it does nothing (it
says so once). ``balance_now`` is the ``balance`` command between runs.

The load is the particle count unless ``weight`` says otherwise, as LAMMPS' ``weight``
keyword: a particle weighs ``(1 - factor) + factor * c / c_mean`` with ``c`` its cost and
``c_mean`` the mean over all particles.

- ``weight neigh factor``: ``c = 1 + PAIR_COST * p`` with ``p`` the particle's pairs in the
  neighbour list: a particle's own work (integration, binning, walls, ghost exchange) plus its
  pairs' (the contact kernel's work is per pair; a settled bed has ~8 pairs per particle, a
  falling cloud none). LAMMPS' ``c`` is the pairs alone, which leaves a falling cloud with
  next to no weight and puts a whole pour's cloud on one rank. Deterministic: two runs move
  the same cuts.
- ``weight time factor``: ``c`` the rank's measured busy time since the last balance (wall time
  less the time spent waiting in MPI calls) shared equally among its particles. The cuts follow
  the machine's real timing, so two runs need not cut alike.
"""
from __future__ import annotations

import time

import numpy as np

from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix

BINS = 4096
# one pair in the neighbour list costs this much of one particle's own work per step: on the
# pour benchmark (2 ranks, 20k spheres) 0.3, 0.6 and 1.0 ran within 5% of each other, 0.6
# fastest (40 s balanced every 500 steps; 55 s by count every 1000); LAMMPS' weighting by
# pairs alone (no particle term) put the whole falling cloud on one rank and gained under 6%
PAIR_COST = 0.6


WEIGHTS = ("neigh", "time")


def check_weight(weight: tuple[str, float] | None, what: str, styles=WEIGHTS,
                 factor_token: str | None = None) -> None:
    """A ``weight style factor`` of ``what`` (``fix balance``, ``balance``), or InputError
    (``factor_token``: the factor as the script wrote it)."""
    if weight is None:
        return
    style, factor = weight
    if style not in styles:
        if style == "time" and what == "balance":
            raise InputError("balance weight time needs timings of a run: use it with fix "
                             "balance (or weight neigh here)", token=style)
        raise unknown(f"{what} weight style", style, styles)
    if not 0.0 <= factor <= 1.0:
        token = factor_token or str(factor)
        raise InputError(f"{what} weight {style}: factor must be in [0, 1], got {token}",
                         token=token)


class FixBalance(Fix):
    def __init__(self, id: str, every: int, thresh: float, dims: str, group: str = "all",
                 weight: tuple[str, float] | None = None):
        super().__init__(id, group)
        check_weight(weight, "fix balance")
        self.weight = weight
        if every < 0:
            raise InputError(f"fix balance: Nfreq must be >= 0, got {every}", token=str(every))
        if thresh < 1.0:
            raise InputError(f"fix balance: thresh must be >= 1.0, got {thresh}",
                             token=str(thresh))
        self.every, self.thresh, self.dims = int(every), float(thresh), dims
        self.last = None            # step of the last balance
        self.imbalance = 1.0        # f_ID: largest load / mean at the last balance
        self.balances = 0
        self._clock = None          # (wall, waited) at the last balance: ``weight time``

    def setup(self, sim) -> None:
        if sim.comm is None:
            sim.log(f"note: fix {self.id} balance has no effect on one process")

    def due(self, step: int) -> bool:
        return self.last is None or (self.every > 0 and step - self.last >= self.every)

    def compute_scalar(self, sim) -> float:
        return self.imbalance


def rebalance(domain, sim, fix: FixBalance) -> None:
    """New cuts for ``domain.grid`` when the loads are out of balance (every rank calls it)."""
    s = sim.state
    fix.last = sim.step
    weights = particle_weights(domain, sim, fix)
    load = float(s.n) if weights is None else float(weights.sum())
    largest, total = domain.max(load), domain.sum(load)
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
        counts = np.histogram(np.clip(frac, 0.0, 1.0), bins=BINS, range=(0.0, 1.0),
                              weights=weights)[0]
        counts = counts.astype(np.int64 if weights is None else np.float64)
        summed = np.empty_like(counts)
        domain.comm.Allreduce(counts, summed, op=domain._mpi.SUM)
        cdf = np.concatenate([[0], np.cumsum(summed)]).astype(np.float64)
        edges = np.linspace(0.0, 1.0, BINS + 1)
        targets = cdf[-1] * np.arange(1, parts) / parts
        inner = np.interp(targets, cdf, edges)
        grid.cuts[ax] = np.concatenate([[0.0], inner, [1.0]])
    fix.balances += 1


def particle_weights(domain, sim, fix: FixBalance) -> np.ndarray | None:
    """Each owned particle's weight under ``fix``'s ``weight`` (None: each weighs 1)."""
    if fix.weight is None:
        return None
    style, factor = fix.weight
    s = sim.state
    if style == "neigh":
        cost = neigh_cost(pair_counts(domain, sim))
    else:
        clock = (time.perf_counter(), domain.waited)
        last = fix._clock
        busy = 0.0 if last is None else (clock[0] - last[0]) - (clock[1] - last[1])
        fix._clock = clock
        cost = np.full(s.n, max(busy, 0.0) / max(s.n, 1))
    total, count = domain.sum(float(cost.sum())), domain.sum(float(s.n))
    if total <= 0.0 or count == 0:
        return None         # the first balance of ``weight time``: nothing measured yet
    return (1.0 - factor) + factor * cost / (total / count)


def neigh_cost(pairs: np.ndarray) -> np.ndarray:
    """``weight neigh``'s cost of a particle with ``pairs`` pairs in the list."""
    return 1.0 + PAIR_COST * pairs


def _pairs_per_row(nl) -> np.ndarray:
    """Each row's pairs in the half list, as i and as j."""
    rows = nl.start.shape[0] - 1
    return (np.diff(nl.start) + np.bincount(nl.j, minlength=rows)[:rows]).astype(np.float64)


def pair_counts(domain, sim) -> np.ndarray:
    """Pairs of each owned particle in the current neighbour list (0 for one that came since
    it was built)."""
    s, nl = sim.state, sim.neighbor
    if domain.view is None or nl.n_pairs == 0:
        return np.zeros(s.n)
    per_row = _pairs_per_row(nl)
    rows = per_row.shape[0]
    if domain.rows_as_built(s):
        return per_row[:s.n]
    built = nl.built_ids()[:rows]
    order = np.argsort(built)
    at = np.clip(np.searchsorted(built, s.id, sorter=order), 0, rows - 1)
    found = built[order[at]] == s.id
    return np.where(found, per_row[order[at]], 0.0)


def balance_now(sim, axes: str, thresh: float, uniform: bool,
                weight: tuple[str, float] | None = None) -> None:
    """The ``balance`` command: between runs every rank holds every particle, so each computes
    the same cuts, at the exact count (or ``weight neigh``) quantiles, into
    ``sim.processor_cuts``."""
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

    w = None
    if weight is not None:      # by the last run's list (the cost of each particle 1 without)
        nl = sim.neighbor
        pairs = (_pairs_per_row(nl)[:sim.state.n] if nl.n_pairs and nl.describes(sim.state)
                 else np.zeros(sim.state.n))
        cost = neigh_cost(pairs)
        if cost.size:
            w = (1.0 - weight[1]) + weight[1] * cost / cost.mean()
    before = _imbalance(grid(), x, w)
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
        inner = _quantiles(frac, w, np.arange(1, shape[ax]) / shape[ax])
        cuts[ax] = np.concatenate([[0.0], inner, [1.0]])
    sim.processor_cuts = cuts
    after = grid()
    what = "count" if w is None else "weight"
    sim.log(f"balance: imbalance {before:.3f} -> {_imbalance(after, x, w):.3f} (largest "
            f"subdomain {what} / mean) on the {after.describe()} grid")


def _quantiles(frac: np.ndarray, w: np.ndarray | None, q: np.ndarray) -> np.ndarray:
    if w is None:
        return np.quantile(frac, q)
    order = np.argsort(frac, kind="stable")
    cdf = np.cumsum(w[order])
    return np.interp(q * cdf[-1], cdf, frac[order])


def _imbalance(grid, x: np.ndarray, w: np.ndarray | None = None) -> float:
    if x.shape[0] == 0:
        return 1.0
    counts = np.bincount(grid.owner(x), weights=w, minlength=grid.size)
    return float(counts.max() / counts.mean())
