"""Prescribed mesh motion (``fix ID group move/mesh mesh MESHID linear vx vy vz |
rotate origin x y z axis ax ay az period T | wiggle amplitude ax ay az period T``).

The mesh moves in ``initial_integrate`` (with the particles' drift, as LIGGGHTS), so the forces
of a step see the mesh where it is at the end of the step, and the wall velocity entering the
contacts is the motion's velocity at that time. Several motions on one mesh add up, applied in
the order they were declared. The time origin is the step the fix was declared at.

Per step, the mesh's first motion moves the mesh by all of its motions at once
(``TriangleMesh.advance_motions``: one compiled pass over the triangles that moves the vertices
and updates areas, normals and centroids in place); the others only keep their place in the
order. A motion's parameters are fixed when it is declared (as the fix command declares them).
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError, unknown
from ..integrate.fixes import Fix
from .mesh import LINEAR, MOTION_ROW, ROTATE, WIGGLE, TriangleMesh, _cross3, rotation_matrix

STYLES = ("linear", "rotate", "wiggle")
_KINDS = {"linear": LINEAR, "rotate": ROTATE, "wiggle": WIGGLE}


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
        self.kind = _KINDS[style]
        self.velocity = np.asarray(velocity, dtype=np.float64)
        self.origin = np.asarray(origin, dtype=np.float64)
        axis = np.asarray(axis, dtype=np.float64)
        if style == "rotate" and np.linalg.norm(axis) == 0.0:
            raise InputError("move/mesh rotate: the axis must be a nonzero vector", token="axis")
        self.axis = axis / (np.linalg.norm(axis) or 1.0)
        self.period = float(period)
        self.amplitude = np.asarray(amplitude, dtype=np.float64)
        self._mesh = mesh
        self._elapsed = 0.0     # advanced by mesh.advance_motions
        self._field = None      # (A, W) of linear and rotate, made on first use
        mesh.motions.append(self)

    @property
    def omega(self) -> float:
        return 2.0 * np.pi / self.period

    def remove(self, sim) -> None:
        if self in self._mesh.motions:
            self._mesh.motions.remove(self)

    def velocity_field(self) -> tuple[np.ndarray, np.ndarray]:
        """(A, W) of this motion now: v(p) = A + W × p."""
        f = self.field_values()
        return np.array(f[:3]), np.array(f[3:])

    def field_values(self) -> tuple[float, ...]:
        """(A, W) of :meth:`velocity_field` as six Python floats."""
        if self.style == "wiggle":
            c = math.cos(self.omega * self._elapsed)
            a = [x * self.omega * c for x in self.amplitude.tolist()]
            return a[0], a[1], a[2], 0.0, 0.0, 0.0
        if self._field is None:     # constant: the parameters are fixed once declared
            if self.style == "linear":
                self._field = (*self.velocity.tolist(), 0.0, 0.0, 0.0)
            else:
                w = [self.omega * x for x in self.axis.tolist()]
                c = _cross3(w, self.origin)
                self._field = (-c[0], -c[1], -c[2], *w)
        return self._field

    def table_row(self, dt: float) -> np.ndarray:
        """This motion's row of the table the compiled step reads (``mesh._move``)."""
        row = np.zeros(MOTION_ROW)
        if self.style == "linear":
            row[:3] = self.velocity * dt
        elif self.style == "rotate":
            row[:9] = rotation_matrix(self.axis, self.omega * dt).ravel()
            row[9:12] = self.origin
        else:
            row[:3] = self.amplitude
            row[3] = self.omega
        return row

    def initial_integrate(self, sim) -> None:
        m = self._mesh
        if m.motions and m.motions[0] is self:   # the first motion moves by all, in order
            m.advance_motions(sim.dt)

    def state_dict(self) -> dict:
        return {"elapsed": self._elapsed}

    def load_state(self, state: dict) -> None:
        self._elapsed = float(state["elapsed"])
