"""``compute ID group com``: the group's centre of mass, a global vector of 3 (x y z, length
units), from the unwrapped positions (periodic images counted, as LAMMPS); (0, 0, 0) for an
empty group."""
from __future__ import annotations

import numpy as np

from .base import Compute


class CenterOfMass(Compute):
    style = "com"
    vector_size = 3

    def compute_vector(self, sim) -> np.ndarray:
        # imported here: the script package imports the commands, which import the computes
        from ..script.group_functions import center_of_mass
        return center_of_mass(sim, sim.group_rows(self.group))
