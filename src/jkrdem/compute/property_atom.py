"""``compute ID group property/atom attr ...``: per-atom vector (one attribute) or array."""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from .attributes import ATTRIBUTES, atom_values, check_attribute
from .base import Compute


class PropertyAtom(Compute):
    style = "property/atom"

    def __init__(self, id: str, group: str, attributes: list[str]):
        super().__init__(id, group)
        if not attributes:
            raise InputError("compute property/atom needs at least one attribute; allowed: "
                             + ", ".join(ATTRIBUTES))
        self.attributes = [check_attribute(a, "compute property/atom attribute")
                           for a in attributes]
        self.peratom_cols = 0 if len(attributes) == 1 else len(attributes)

    def compute_peratom(self, sim) -> np.ndarray:
        n = sim.state.n
        rows = sim.group_rows(self.group)
        out = np.zeros((n, len(self.attributes)))
        for k, name in enumerate(self.attributes):
            out[rows, k] = atom_values(sim, name, rows)
        return out[:, 0] if self.peratom_cols == 0 else out
