"""``compute ID group ke/atom``: per-atom translational kinetic energy ½ m v² (energy units);
0 for particles outside the group."""
from __future__ import annotations

import numpy as np

from .base import Compute


class KineticEnergyAtom(Compute):
    style = "ke/atom"
    peratom_cols = 0

    def compute_peratom(self, sim) -> np.ndarray:
        s = sim.state
        rows = sim.group_rows(self.group)
        out = np.zeros(s.n)
        v = s.v[rows]
        out[rows] = 0.5 * s.mass[rows] * np.einsum("ij,ij->i", v, v)
        return out
