"""Prescribed mesh motion (``fix ID group move/mesh mesh MESHID linear vx vy vz |
rotate origin x y z axis ax ay az period T | wiggle amplitude ax ay az period T``).

The mesh moves in ``initial_integrate`` (with the particles' drift, as LIGGGHTS), so the forces
of a step see the mesh where it is at the end of the step, and the wall velocity entering the
contacts is the motion's velocity at that time. Several motions on one mesh add up, applied in
the order they were declared. The time origin is the step the fix was declared at.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix
from .mesh import TriangleMesh, _cross, rotation_matrix

STYLES = ("linear", "rotate", "wiggle")


class MoveMesh(Fix):
    moves_particles = False     # moves the mesh only

    def __init__(self, id: str, mesh_id: str, mesh: TriangleMesh, style: str, *,
                 velocity=(0.0, 0.0, 0.0), origin=(0.0, 0.0, 0.0), axis=(0.0, 0.0, 1.0),
                 period: float = 1.0, amplitude=(0.0, 0.0, 0.0), group: str = "all"):
        super().__init__(id, group)
        if style not in STYLES:
            raise unknown("move/mesh style", style, STYLES)
        if style != "linear" and period == 0.0:
            raise InputError(f"move/mesh {style}: period must be nonzero", token="period")
        self.mesh_id = mesh_id
        self.style = style
        self.velocity = np.asarray(velocity, dtype=np.float64)
        self.origin = np.asarray(origin, dtype=np.float64)
        axis = np.asarray(axis, dtype=np.float64)
        if style == "rotate" and np.linalg.norm(axis) == 0.0:
            raise InputError("move/mesh rotate: the axis must be a nonzero vector", token="axis")
        self.axis = axis / (np.linalg.norm(axis) or 1.0)
        self.period = float(period)
        self.amplitude = np.asarray(amplitude, dtype=np.float64)
        self._mesh = mesh
        self._elapsed = 0.0
        mesh.motions.append(self)

    @property
    def omega(self) -> float:
        return 2.0 * np.pi / self.period

    def remove(self, sim) -> None:
        if self in self._mesh.motions:
            self._mesh.motions.remove(self)

    def velocity_field(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, W) of this motion now: v(p) = A + W × p."""
        if self.style == "linear":
            return self.velocity, np.zeros(3)
        if self.style == "rotate":
            w = self.omega * self.axis
            return -_cross(w, self.origin), w
        return self.amplitude * self.omega * np.cos(self.omega * self._elapsed), np.zeros(3)

    def initial_integrate(self, sim) -> None:
        m = self._mesh
        t0, t1 = self._elapsed, self._elapsed + sim.dt
        if self.style == "linear":
            m.vertices += self.velocity * sim.dt
        elif self.style == "rotate":
            rot = rotation_matrix(self.axis, self.omega * sim.dt)
            m.vertices[...] = (m.vertices - self.origin) @ rot.T + self.origin
        else:
            m.vertices += self.amplitude * (np.sin(self.omega * t1) - np.sin(self.omega * t0))
        self._elapsed = t1
        m.update_geometry()

    def state_dict(self) -> dict:
        return {"elapsed": self._elapsed}

    def load_state(self, state: dict) -> None:
        self._elapsed = float(state["elapsed"])
