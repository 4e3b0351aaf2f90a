"""``compute ID group ke`` and ``compute ID group erotate/sphere``: global, extensive scalars."""
from __future__ import annotations

import numpy as np

from .base import Compute

INERTIA = 0.4        # moment of inertia of a solid sphere, I = 0.4 m r^2


class KineticEnergy(Compute):
    """Translational kinetic energy Σ ½ m v² of the group."""
    style = "ke"
    scalar = True
    extensive = True

    def compute_scalar(self, sim) -> float:
        s = sim.state
        rows = sim.group_rows(self.group)
        v = s.v[rows]
        return float(0.5 * np.dot(s.mass[rows], np.einsum("ij,ij->i", v, v)))


class RotationalEnergy(Compute):
    """Rotational kinetic energy Σ ½ I ω² of the group's spheres, I = 0.4 m r²."""
    style = "erotate/sphere"
    scalar = True
    extensive = True

    def compute_scalar(self, sim) -> float:
        s = sim.state
        rows = sim.group_rows(self.group)
        w = s.omega[rows]
        inertia = INERTIA * s.mass[rows] * s.radius[rows] ** 2
        return float(0.5 * np.dot(inertia, np.einsum("ij,ij->i", w, w)))
