"""Reductions over the ranks for what reads the particles during a run: in a run each rank
holds its own particles only (outside the global views of thermo, dumps and ``print``), so a
group function (``count()``, ``xcm()``, ``bound()`` ...) or a ``compute reduce`` that a fix
evaluates every step (``fix wall/reflect ... v_name``, ``fix ave/atom``) adds up, or takes the
extreme of, every rank's part. Every rank evaluates them at the same step, as the fixes that
call them run on every rank. On one process, and between runs, they are the identity."""
from __future__ import annotations

import numpy as np


def partial(sim) -> bool:
    """Whether ``sim.state`` holds this rank's particles only."""
    domain = sim.domain
    return domain is not None and domain.partial


def total(sim, value):
    """``value`` (a number or an array) summed over the ranks."""
    if not partial(sim):
        return value
    return sim.domain.sum(np.asarray(value, dtype=np.float64) if np.ndim(value) else
                          float(value))


def extreme(sim, value: float, largest: bool) -> float:
    """The largest (or least) ``value`` over the ranks; a rank with nothing gives ±inf."""
    if not partial(sim):
        return value
    return sim.domain.max(value) if largest else sim.domain.min(value)
